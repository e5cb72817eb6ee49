eyecatch_module(core
  SOURCES ball_estimate.cc camera_model.cc error.cc foveated_camera.cc frame_metadata.cc pinhole_camera.cc
  PUBLIC_DEPS Eigen3::Eigen)
