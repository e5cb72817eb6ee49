eyecatch_module(sim
  SOURCES atomic_file.cc read_file.cc batch.cc bvh_writer.cc report_page.cc trial_page.cc batch_report.cc batch_verify.cc build_info.cc closed_loop.cc closed_loop_eyes.cc closed_loop_result.cc dataset.cc
          frame_label.cc human_comparison.cc meas_reason.cc observer_stats.cc perception_grid.cc regression.cc regression_frames.cc timeline_compare.cc visible_snr.cc sha256.cc stage_options.cc sweep.cc trial_files.cc
          output_queue.cc trial_outcome.cc trial_runner.cc trial_writer.cc
  PUBLIC_DEPS eyecatch::core eyecatch::scenes eyecatch::render eyecatch::perception eyecatch::estimator
              eyecatch::motor nlohmann_json::nlohmann_json  # sim/regression.h, sim/read_file.h
  PRIVATE_DEPS TBB::tbb OpenSSL::Crypto)
# The build is recorded in batch manifests.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _eyecatch_bt)
set_source_files_properties(build_info.cc PROPERTIES COMPILE_DEFINITIONS
  "EYECATCH_BUILD_VERSION=\"${PROJECT_VERSION}\";EYECATCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";EYECATCH_BUILD_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";EYECATCH_BUILD_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_eyecatch_bt}} -ffp-contract=off\"")
