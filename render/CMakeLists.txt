eyecatch_module(render
  SOURCES eye_camera.cc eye_renderer.cc image_compare.cc image_io.cc video_writer.cc
          internal/camera_path.cc internal/embree_handles.cc internal/embree_isa.cc internal/mesh.cc
          internal/adaptive_sampling.cc internal/pixel_sampler.cc internal/scene_geometry.cc internal/sensor_noise.cc internal/shading.cc
          internal/smear_footprint.cc internal/srgb.cc internal/ray_packets.cc internal/tile_renderer.cc
  PUBLIC_DEPS eyecatch::core eyecatch::scenes
  PRIVATE_DEPS embree TBB::tbb OpenImageIO::OpenImageIO PkgConfig::FFmpeg)
# The batch loops (core/float_math.h) call sqrt; without errno they vectorise, with the same results
# (a source property: it must come after the shared flags' -fno-fast-math).
set_source_files_properties(internal/adaptive_sampling.cc internal/camera_path.cc internal/pixel_sampler.cc internal/shading.cc internal/srgb.cc
  internal/tile_renderer.cc
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)
