eyecatch_module(perception
  SOURCES ball_detector.cc binned_detect.cc cap_fit.cc cap_in_image.cc clean_measure.cc detector_options.cc gate.cc neural_noise.cc
          faint_streak.cc matched_search.cc pooled_measure.cc pooled_verdict.cc pooled_occlusion.cc pooled_streak.cc retinal_motion.cc
          looming.cc sensor_model.cc stereo_depth.cc swept_cap_fit.cc
          internal/arc_search.cc internal/band_kernels.cc internal/binned_camera.cc internal/chroma_classifier.cc
          internal/cap_models.cc internal/chessboard_distance.cc internal/edge_coverage.cc internal/footprint_model.cc
  PUBLIC_DEPS eyecatch::core
  PRIVATE_DEPS ${OpenCV_LIBS})
# The batch kernels (internal/footprint_model.h, internal/band_kernels.h) call sqrt: without errno they
# vectorise, with the same results.
set_source_files_properties(internal/footprint_model.cc internal/band_kernels.cc PROPERTIES COMPILE_OPTIONS
                            -fno-math-errno)
