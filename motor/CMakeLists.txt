eyecatch_module(motor
  SOURCES body_ik.cc gaze_controller.cc hand_controller.cc head_controller.cc interception.cc min_jerk.cc
  PUBLIC_DEPS eyecatch::core eyecatch::scenes)
