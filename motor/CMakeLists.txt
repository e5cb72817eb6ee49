eyecatch_module(motor
  SOURCES body_ik.cc eye_in_head.cc gaze_controller.cc hand_controller.cc head_controller.cc interception.cc min_jerk.cc
          rotation_submovement.cc submovement_decomposition.cc vergence.cc
  PUBLIC_DEPS eyecatch::core eyecatch::scenes
  PRIVATE_DEPS Ceres::ceres)
