#include "motor/body_ik.h"

#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace eyecatch::motor {

using scenes::JointVector;
using scenes::kNumJoints;

bool IkOptions::IsValid(std::string* why) const {
  if (!(damping > 0 && max_iterations > 0 && tolerance_m > 0 && torso_weight > 0 && posture_gain >= 0)) {
    if (why) *why = "IK options must be positive";
    return false;
  }
  return true;
}

IkResult SolvePalmIk(const scenes::Humanoid& body, const JointVector& q_start, scenes::Side side,
                     const Eigen::Vector3d& p_target, const IkOptions& o) {
  const int arm0 = side == scenes::Side::kRight ? scenes::kRShoulderFlex : scenes::kLShoulderFlex;
  // The joints this task moves: torso (3), shoulder (3), elbow (1).
  constexpr int kDof = 7;
  const int index[kDof] = {scenes::kTorsoYaw, scenes::kTorsoPitch, scenes::kTorsoRoll, arm0, arm0 + 1, arm0 + 2, arm0 + 3};
  Eigen::Matrix<double, kDof, 1> w_inv;
  w_inv << 1 / o.torso_weight, 1 / o.torso_weight, 1 / o.torso_weight, 1, 1, 1, 1;

  IkResult r;
  r.q = body.Clamp(q_start);
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    const scenes::HumanoidPose pose = body.ForwardKinematics(r.q);
    const Eigen::Vector3d e = p_target - body.PalmPosition_W(pose, side);
    r.error_m = e.norm();
    if (r.error_m < o.tolerance_m) break;
    const Eigen::Matrix<double, 3, kNumJoints> J_full = body.PalmJacobian(pose, side);
    Eigen::Matrix<double, 3, kDof> J;
    for (int k = 0; k < kDof; ++k) J.col(k) = J_full.col(index[k]);
    const Eigen::Matrix<double, kDof, 3> JW = w_inv.asDiagonal() * J.transpose();
    const Eigen::Matrix3d A = J * JW + o.damping * o.damping * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, kDof, 3> J_pinv = JW * A.ldlt().solve(Eigen::Matrix3d::Identity());
    // Steps are limited to 5 cm of palm travel for stability far from the target.
    const Eigen::Vector3d e_step = r.error_m > 0.05 ? Eigen::Vector3d(e * (0.05 / r.error_m)) : e;
    Eigen::Matrix<double, kDof, 1> posture;
    for (int k = 0; k < kDof; ++k) posture[k] = o.posture_gain * (body.rest()[index[k]] - r.q[index[k]]);
    const Eigen::Matrix<double, kDof, 1> dq =
        J_pinv * e_step + (Eigen::Matrix<double, kDof, kDof>::Identity() - J_pinv * J) * posture;
    for (int k = 0; k < kDof; ++k) r.q[index[k]] += dq[k];
    r.q = body.Clamp(r.q);
  }
  r.error_m = (p_target - body.PalmPosition_W(body.ForwardKinematics(r.q), side)).norm();
  return r;
}

}  // namespace eyecatch::motor
