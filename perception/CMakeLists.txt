eyecatch_module(perception
  SOURCES ball_detector.cc
  PUBLIC_DEPS eyecatch::core
  PRIVATE_DEPS ${OpenCV_LIBS})
