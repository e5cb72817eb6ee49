include(GoogleTest)

# eyecatch_test(<name> SOURCES ... DEPS ... [WHOLE] [HEAVY] [TIMEOUT s] [COST s]): one GoogleTest binary
# per module. Unit tests are discovered one by one; WHOLE registers the binary as one test (suites sharing
# an expensive fixture, such as closed-loop trials, run it once). HEAVY: many closed-loop trials or a
# grid of rendered frames through code the other tests already run under the sanitizers; built and run
# in the optimised builds only (under ASan they would cost minutes of the suite and find nothing new).
# NUMERIC, TRIALS: how the test compiles (eyecatch_fast_compile in cmake/EyecatchFlags.cmake).
# COST (about the seconds a test takes) lets ctest start the long ones first even without the timings
# of a previous run (a clean clone), so that the suite does not end on one long test and one idle core.
function(eyecatch_test name)
  cmake_parse_arguments(T "WHOLE;HEAVY;NUMERIC;TRIALS" "TIMEOUT;COST" "SOURCES;DEPS" ${ARGN})
  if(T_HEAVY AND EYECATCH_SANITIZE)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} eyecatch::flags GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    EYECATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EYECATCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # One precompiled header for every test binary of an optimisation level: the first one's.
  set(kind "")
  if(T_NUMERIC)
    set(kind NUMERIC)
  elseif(T_TRIALS)
    set(kind TRIALS)
  endif()
  eyecatch_glue_level(level TRUE "${T_NUMERIC}" "${T_TRIALS}")
  get_property(pch_owner GLOBAL PROPERTY "EYECATCH_TEST_PCH${level}")
  if(pch_owner)
    eyecatch_fast_compile(${name} TEST ${kind} PCH_FROM ${pch_owner})
  else()
    eyecatch_fast_compile(${name} TEST ${kind} PCH <gtest/gtest.h> <gmock/gmock.h>)
    set_property(GLOBAL PROPERTY "EYECATCH_TEST_PCH${level}" ${name})
  endif()
  # GCC 12 at -O1 with the precompiled header reports std::string(MACRO) + "literal" as out of bounds
  # (false positives of the family of -Wrestrict's, GCC bug 105329).
  target_compile_options(${name} PRIVATE "$<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds;-Wno-stringop-overflow>")
  # Under the sanitizers the test code itself gets ASan only: UBSan's checks are for the project's code
  # (libraries and program), and were a third of the tests' compile time.
  if(EYECATCH_SANITIZE)
    target_compile_options(${name} PRIVATE -fno-sanitize=undefined)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  if(T_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} COST ${T_COST})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} COST ${T_COST})
  endif()
endfunction()

# The camera tests compare with OpenCV's own projections (calib3d: projectPoints, fisheye); the video
# tests decode view.mp4 with its FFmpeg reader (videoio).
find_package(OpenCV REQUIRED COMPONENTS core calib3d videoio)
eyecatch_test(core_test SOURCES
  core/abi_check_test.cc core/camera_test.cc core/random_test.cc core/ballistics_test.cc core/frame_metadata_test.cc
  core/parse_number_test.cc core/choice_test.cc
  DEPS eyecatch::core opencv_core opencv_calib3d)
eyecatch_test(scenes_test SOURCES
  scenes/scene_loader_test.cc scenes/ball_flight_test.cc scenes/humanoid_test.cc
  DEPS eyecatch::scenes)
eyecatch_test(render_test TRIALS SOURCES render/eye_renderer_test.cc render/world_look_test.cc render/motion_blur_render_test.cc render/adaptive_sampling_test.cc render/smear_tier_test.cc render/image_io_test.cc render/pixel_sampler_test.cc
  render/sensor_noise_test.cc render/srgb_test.cc render/camera_path_test.cc render/embree_isa_test.cc
  render/eye_camera_test.cc render/video_writer_test.cc
  DEPS eyecatch::render TBB::tbb opencv_videoio OpenImageIO::OpenImageIO)
eyecatch_test(perception_test NUMERIC SOURCES
  perception/ball_detector_test.cc perception/motion_blur_test.cc perception/cap_fit_test.cc perception/chessboard_distance_test.cc
  perception/band_kernels_test.cc perception/chroma_classifier_test.cc perception/footprint_model_test.cc
  perception/gate_test.cc perception/neural_noise_test.cc perception/observer_prior_test.cc
  perception/pooled_measure_test.cc perception/matched_search_test.cc perception/pooled_occlusion_test.cc perception/hard_cases_test.cc
  perception/detector_options_test.cc perception/binned_detection_test.cc perception/stereo_depth_test.cc perception/swept_cap_fit_test.cc
  perception/looming_test.cc
  DEPS eyecatch::perception eyecatch::render)
eyecatch_test(perception_trial_test TRIALS WHOLE COST 15 SOURCES perception/distractor_trial_test.cc perception/dim_light_trial_test.cc
  DEPS eyecatch::sim)
eyecatch_test(estimator_test NUMERIC SOURCES estimator/unscented_kalman_filter_test.cc estimator/ball_tracker_test.cc
  estimator/consistency_test.cc estimator/kalman_filter_test.cc estimator/extended_kalman_filter_test.cc
  estimator/ball_models_test.cc estimator/chi_square_test.cc estimator/trajectory_fit_test.cc
  estimator/spherical_vs_converted_test.cc estimator/size_hypotheses_test.cc
  DEPS eyecatch::estimator)
eyecatch_test(motor_test TRIALS SOURCES
  motor/min_jerk_test.cc motor/submovement_test.cc motor/gaze_controller_test.cc motor/head_controller_test.cc
  motor/body_ik_test.cc motor/rotation_submovement_test.cc motor/eye_in_head_test.cc motor/hand_controller_test.cc
  motor/interception_test.cc motor/submovement_decomposition_test.cc motor/vergence_test.cc
  DEPS eyecatch::motor Ceres::ceres)
eyecatch_test(perception_grid_test TRIALS COST 30 SOURCES sim/perception_grid_test.cc sim/adaptive_sampling_accuracy_test.cc DEPS eyecatch::sim TBB::tbb)
eyecatch_test(human_comparison_test TRIALS HEAVY COST 60 TIMEOUT 900 SOURCES sim/human_comparison_test.cc DEPS eyecatch::sim)
# The command line's own pieces that need no program run.
eyecatch_test(tools_test SOURCES tools/csv_table_test.cc
  ${PROJECT_SOURCE_DIR}/tools/eyecatch/csv_table.cc DEPS eyecatch::core)
eyecatch_test(sim_test TRIALS WHOLE COST 40 SOURCES sim/closed_loop_test.cc sim/filter_replay_test.cc sim/trial_outcome_test.cc sim/meas_reason_test.cc
  sim/trial_writer_thread_test.cc sim/binocular_trial_test.cc sim/unknown_size_trial_test.cc
  sim/looming_trial_test.cc sim/option_matrix_test.cc DEPS eyecatch::sim TBB::tbb nlohmann_json::nlohmann_json)
eyecatch_test(e2e_test COST 10 SOURCES e2e/cli_test.cc e2e/detect_test.cc e2e/emulated_cpu_test.cc e2e/catch_outputs_test.cc
              DEPS eyecatch::core eyecatch::render eyecatch::sim nlohmann_json::nlohmann_json opencv_videoio)
eyecatch_test(batch_cli_test WHOLE COST 40 SOURCES e2e/batch_cli_test.cc DEPS eyecatch::render nlohmann_json::nlohmann_json)
eyecatch_test(bad_input_test SOURCES e2e/bad_input_test.cc DEPS eyecatch::core)
eyecatch_test(disk_full_test SOURCES e2e/disk_full_test.cc DEPS eyecatch::core)
eyecatch_test(regress_test COST 30 SOURCES e2e/regress_test.cc DEPS eyecatch::core eyecatch::render)
# eyecatch report's pages in headless Chromium (skipped without it), and catch's motion.bvh.
eyecatch_test(report_test HEAVY WHOLE COST 25 SOURCES e2e/report_test.cc DEPS eyecatch::scenes nlohmann_json::nlohmann_json)
foreach(t e2e_test batch_cli_test bad_input_test disk_full_test regress_test report_test)
  if(NOT TARGET ${t})  # a HEAVY test under the sanitizers
    continue()
  endif()
  add_dependencies(${t} eyecatch)
  target_compile_definitions(${t} PRIVATE EYECATCH_EXE="$<TARGET_FILE:eyecatch>")
endforeach()
eyecatch_test(batch_test SOURCES sim/sha256_test.cc sim/visible_snr_test.cc sim/batch_report_test.cc sim/trial_variation_test.cc
  sim/frame_label_test.cc sim/bvh_writer_test.cc sim/stage_options_test.cc
  sim/output_queue_test.cc
  DEPS eyecatch::sim nlohmann_json::nlohmann_json)

# A real single-node Slurm cluster on localhost (installs slurm-wlm and munge when absent; root). Not
# under the sanitizers: it checks the cluster's integration; the sharded batch's code runs in batch_cli.
if(NOT EYECATCH_SANITIZE)
  add_test(NAME slurm_array COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:eyecatch> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_array PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# cmake --install to a temporary prefix, the installed program, and examples/consumer built against it
# with the default flags and -march=native. Release only (a consumer builds against the optimised
# libraries, as a user's would).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME install_consumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   $<IF:$<TARGET_EXISTS:eyecatch_python>,python,no-python>)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 COST 60 ENVIRONMENT CMAKE=${CMAKE_COMMAND})
endif()

# The Python package (python/) in the build tree, against the program.
if(TARGET eyecatch_python)
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/python/test_eyecatch.py -v)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300 COST 15
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EYECATCH_EXE=$<TARGET_FILE:eyecatch>")
  # eyecatch.render, detect, batch, sweep and dataset against the program's commands.
  add_test(NAME python_stages COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/python/test_stages.py -v)
  set_tests_properties(python_stages PROPERTIES TIMEOUT 300 COST 10
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EYECATCH_EXE=$<TARGET_FILE:eyecatch>;EYECATCH_SCENE=${PROJECT_SOURCE_DIR}/scenes/default.yaml")
  # eyecatch.torch.EyeDataset over a dataset the program makes (python3-torch, python3-openimageio).
  add_test(NAME python_torch_dataset COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/python/test_torch_dataset.py -v)
  set_tests_properties(python_torch_dataset PROPERTIES TIMEOUT 300 COST 15
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EYECATCH_EXE=$<TARGET_FILE:eyecatch>;EYECATCH_SCENE=${PROJECT_SOURCE_DIR}/scenes/default.yaml")
  # examples/python/noise_study.py with tiny settings.
  add_test(NAME python_noise_study COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/python/test_noise_study.py -v)
  set_tests_properties(python_noise_study PROPERTIES TIMEOUT 300 COST 15
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EYECATCH_NOISE_STUDY=${PROJECT_SOURCE_DIR}/examples/python/noise_study.py")
endif()

# Docs that run: every command in the README's sh blocks against the program, in a temporary directory
# with small sizes, and the figures the README states next to them (tests/docs/readme_commands_test.py).
# Skipped (exit 77) under the sanitizers: minutes of trials there, and the commands are the release's.
add_test(NAME readme_commands COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_commands_test.py -v)
set_tests_properties(readme_commands PROPERTIES TIMEOUT 600 COST 60 SKIP_RETURN_CODE 77
  ENVIRONMENT "EYECATCH_EXE=$<TARGET_FILE:eyecatch>;EYECATCH_SOURCE_DIR=${PROJECT_SOURCE_DIR};EYECATCH_SANITIZE=${EYECATCH_SANITIZE}")
