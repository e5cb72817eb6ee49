#pragma once
// Body: weighted damped least-squares inverse kinematics of the palm position over the torso and one
// arm, with joint limits and a posture term, started from the previous configuration (the blend with
// the previous time step that the report describes):
//   dq = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1 e  +  (I - J+ J) k (q_rest - q),
// with W weighting torso joints heavier than arm joints (the torso moves only when the arm cannot
// reach), iterated with clamping to the joint limits. The head (neck) and the other arm are left as
// given; the feet stay on the ground because the pelvis is fixed.

#include <string>

#include <Eigen/Core>

#include "scenes/humanoid.h"

namespace eyecatch::motor {

struct IkOptions {
  double damping = 0.02;       // lambda (m)
  int max_iterations = 30;
  double tolerance_m = 1e-4;
  double torso_weight = 6.0;   // cost of torso motion relative to the arm
  double posture_gain = 0.05;  // pull toward the rest posture in the null space

  bool IsValid(std::string* why) const;
};

struct IkResult {
  scenes::JointVector q;
  double error_m = 0.0;  // remaining palm position error
  int iterations = 0;
};

IkResult SolvePalmIk(const scenes::Humanoid& body, const scenes::JointVector& q_start, scenes::Side side,
                     const Eigen::Vector3d& p_target_W, const IkOptions& options);

}  // namespace eyecatch::motor
