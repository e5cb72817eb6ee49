eyecatch_module(perception
  SOURCES ball_detector.cc cap_fit.cc gate.cc neural_noise.cc internal/arc_search.cc internal/chroma_classifier.cc internal/edge_coverage.cc
  PUBLIC_DEPS eyecatch::core
  PRIVATE_DEPS ${OpenCV_LIBS})
