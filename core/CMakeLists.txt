eyecatch_module(core
  SOURCES abi_check.cc ball_estimate.cc camera_model.cc error.cc fisheye_camera.cc foveated_camera.cc frame_metadata.cc
          csv_records.cc median.cc parse_number.cc pinhole_camera.cc
  PUBLIC_DEPS Eigen3::Eigen)
# The camera models' ray batches (core/float_math.h) call sqrt; without errno they vectorise, with the
# same results. A source property, so it comes after the shared flags' -fno-fast-math (which would
# turn errno back on).
set_source_files_properties(fisheye_camera.cc foveated_camera.cc pinhole_camera.cc
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)
