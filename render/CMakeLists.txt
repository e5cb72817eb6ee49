eyecatch_module(render
  SOURCES eye_renderer.cc image_compare.cc image_io.cc video_writer.cc
          internal/embree_handles.cc internal/mesh.cc internal/srgb.cc internal/textures.cc
  PUBLIC_DEPS eyecatch::core eyecatch::scenes
  PRIVATE_DEPS embree TBB::tbb OpenImageIO::OpenImageIO ${OpenCV_LIBS})
