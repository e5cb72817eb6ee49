eyecatch_module(estimator
  SOURCES ball_models.cc ball_tracker.cc chi_square.cc trajectory_fit.cc internal/ball_filter.cc
  PUBLIC_DEPS eyecatch::core
  PRIVATE_DEPS Ceres::ceres)
