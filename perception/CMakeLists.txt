eyecatch_module(perception
  SOURCES ball_detector.cc cap_fit.cc gate.cc neural_noise.cc internal/arc_search.cc internal/band_kernels.cc internal/chroma_classifier.cc
          internal/edge_coverage.cc internal/footprint_model.cc
  PUBLIC_DEPS eyecatch::core
  PRIVATE_DEPS ${OpenCV_LIBS})
# The cap fit's batch kernel (internal/footprint_model.h) calls sqrt: without errno it vectorises, with
# the same results.
set_source_files_properties(internal/footprint_model.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
