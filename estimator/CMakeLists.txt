eyecatch_module(estimator
  SOURCES ball_tracker.cc
  PUBLIC_DEPS eyecatch::core)
