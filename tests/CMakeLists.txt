include(GoogleTest)

# eyecatch_test(<name> SOURCES ... DEPS ... [WHOLE]): one GoogleTest binary per module. Unit tests are
# discovered one by one; WHOLE registers the binary as one test (suites sharing an expensive fixture,
# such as closed-loop trials, run it once).
function(eyecatch_test name)
  cmake_parse_arguments(T "WHOLE" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} eyecatch::flags GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    EYECATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EYECATCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(T_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
endfunction()

eyecatch_test(core_test SOURCES
  core/camera_test.cc core/random_test.cc core/ballistics_test.cc core/frame_metadata_test.cc
  DEPS eyecatch::core)
eyecatch_test(scenes_test SOURCES
  scenes/scene_loader_test.cc scenes/ball_flight_test.cc scenes/humanoid_test.cc
  DEPS eyecatch::scenes)
eyecatch_test(render_test SOURCES render/eye_renderer_test.cc render/image_io_test.cc
  DEPS eyecatch::render TBB::tbb)
eyecatch_test(perception_test SOURCES
  perception/ball_detector_test.cc perception/cap_fit_test.cc perception/chroma_classifier_test.cc
  perception/gate_test.cc perception/neural_noise_test.cc
  DEPS eyecatch::perception eyecatch::render)
eyecatch_test(perception_trial_test WHOLE SOURCES perception/distractor_trial_test.cc DEPS eyecatch::sim)
eyecatch_test(estimator_test SOURCES estimator/unscented_kalman_filter_test.cc estimator/ball_tracker_test.cc
  DEPS eyecatch::estimator)
eyecatch_test(motor_test SOURCES
  motor/min_jerk_test.cc motor/submovement_test.cc motor/gaze_controller_test.cc motor/head_controller_test.cc
  motor/body_ik_test.cc
  DEPS eyecatch::motor)
eyecatch_test(sim_test WHOLE SOURCES sim/closed_loop_test.cc DEPS eyecatch::sim TBB::tbb)
eyecatch_test(e2e_test WHOLE SOURCES e2e/cli_test.cc e2e/detect_test.cc DEPS eyecatch::core)
add_dependencies(e2e_test eyecatch)
target_compile_definitions(e2e_test PRIVATE EYECATCH_EXE="$<TARGET_FILE:eyecatch>")
