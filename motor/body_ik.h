#pragma once
// Body: inverse kinematics of the catching palm over the torso and one arm (shoulder 3, elbow,
// pronation, wrist 2), with joint limits and a posture term. The pelvis is fixed over the feet, so the feet stay on
// the ground; the head rides on the torso with its own (neck) angles, which are left as given, as is
// the other arm.
//
// SolvePalmIk: damped least squares with task priorities, iterated from q_start with the joint limits.
// In joint coordinates scaled by W^-1/2 (W weights the torso heavier than the arm),
//   dq1 = J_p# e_p                                   palm position, first;
//   dq2 = (J_n N_p)# (e_n - J_n dq1)                 palm normal, in the position task's null space;
//   dq3 = N_pn k (q_rest - q)                        posture, in the null space of both;
// with A# = A^T (A A^T + lambda^2 I)^-1, N = I - A# A, e_p the position error, e_n the rotation that
// turns the palm normal onto its target and J_n the palm's angular Jacobian across the normal. The
// arm makes the position step alone when it can; the torso joins only when the arm cannot (out of
// reach, or at its limits). The normal is turned by the arm (seven joints for five task dimensions), the posture pulls the arm toward rest through the arm and the torso through both, once
// per solve. Joints a step would push past a limit are frozen there and the step solved again without
// them, so lower tasks never undo higher ones; a normal the arm cannot meet is met as well as it can.
//
// SolveBodyIk: the report's scheme from the previous tick's posture q_prev: solve for the arm alone
// and for torso and arm together, average the two configurations, blend the average with q_prev, and
// correct the blend with the weighted solve so that the palm lands on its target.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "scenes/humanoid.h"

namespace eyecatch::motor {

struct IkOptions {
  double damping = 0.02;                 // lambda of the position task (m)
  double normal_damping = 0.3;          // lambda of the palm normal task (rad): it yields when it can't be met
  int max_iterations = 40;
  double tolerance_m = 1e-4;
  double normal_tolerance_rad = 0.01;
  double torso_weight = 50.0;            // cost of torso motion relative to the arm
  double posture_gain = 0.1;             // share of the way back to rest posture per solve, in the null space
  double blend = 0.5;                    // SolveBodyIk: share of the new average against q_prev

  bool IsValid(std::string* why) const;
};

struct PalmTarget {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> normal_W;  // unit; none: the palm's orientation is free
};

struct IkResult {
  scenes::JointVector q;
  double error_m = 0.0;           // remaining palm position error
  double normal_error_rad = 0.0;  // remaining angle between palm normal and its target (0 if none)
  int iterations = 0;
};

// Which joints a solve may move.
enum class IkJoints { kArm, kTorsoAndArm };

IkResult SolvePalmIk(const scenes::Humanoid& body, const scenes::JointVector& q_start, scenes::Side side,
                     const PalmTarget& target, const IkOptions& options, IkJoints joints = IkJoints::kTorsoAndArm);
IkResult SolveBodyIk(const scenes::Humanoid& body, const scenes::JointVector& q_prev, scenes::Side side,
                     const PalmTarget& target, const IkOptions& options);

}  // namespace eyecatch::motor
