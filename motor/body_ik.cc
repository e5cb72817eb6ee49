#include "motor/body_ik.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

namespace eyecatch::motor {

using scenes::JointVector;
using scenes::kNumJoints;

namespace {

// The joints a palm task moves: torso (3), shoulder (3), elbow, pronation, wrist (2).
constexpr int kDof = 3 + scenes::kArmJoints;
using DofVector = Eigen::Matrix<double, kDof, 1>;
using DofMatrix = Eigen::Matrix<double, kDof, kDof>;
using TaskJacobian = Eigen::Matrix<double, 3, kDof>;

// Per iteration: at most 5 cm of palm travel, 0.05 rad of palm turn and 0.2 rad of any joint (near
// singular postures a damped step can still be large).
constexpr double kMaxTravel = 0.05, kMaxTurn = 0.05, kMaxJointStep = 0.2;
// The torso helps the position step when the arm alone leaves more than this share of it undone.
constexpr double kArmShortfall = 0.2;
// Within this share of its range from a limit, a joint is pushed back by kLimitPush of the intrusion
// per iteration (in the null space of the tasks).
constexpr double kLimitMargin = 0.1, kLimitPush = 0.3;
// Position-only iterations that finish a solve whose lower tasks kept the palm off its target.
constexpr int kPolishIterations = 20;

// A# = A^T (A A^T + lambda^2 I)^-1.
template <int R>
Eigen::Matrix<double, kDof, R> DampedPinv(const Eigen::Matrix<double, R, kDof>& A, double lambda) {
  const Eigen::Matrix<double, R, R> M = A * A.transpose() + lambda * lambda * Eigen::Matrix<double, R, R>::Identity();
  return A.transpose() * M.ldlt().solve(Eigen::Matrix<double, R, R>::Identity());
}

double AngleBetweenUnit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

class PalmSolver {
 public:
  PalmSolver(const scenes::Humanoid& body, scenes::Side side, const PalmTarget& target, const IkOptions& o,
             IkJoints joints)
      : body_(body), side_(side), target_(target), o_(o) {
    const int arm0 = side == scenes::Side::kRight ? scenes::kRShoulderFlex : scenes::kLShoulderFlex;
    index_[0] = scenes::kTorsoYaw, index_[1] = scenes::kTorsoPitch, index_[2] = scenes::kTorsoRoll;
    for (int k = 0; k < scenes::kArmJoints; ++k) index_[3 + k] = arm0 + k;
    // W^-1/2: the torso is heavier, or locked for an arm-only solve.
    weight_.setOnes();
    weight_.head<3>().setConstant(joints == IkJoints::kArm ? 0.0 : 1.0 / std::sqrt(o.torso_weight));
  }

  // Position and normal errors at q.
  void Errors(const JointVector& q, IkResult& r) const {
    const scenes::HumanoidPose pose = body_.ForwardKinematics(q);
    r.error_m = (target_.p_W - body_.PalmPosition_W(pose, side_)).norm();
    r.normal_error_rad = target_.normal_W ? AngleBetweenUnit(body_.PalmNormal_W(pose, side_), *target_.normal_W) : 0.0;
  }

  // One iteration from q; `lower` adds the normal task, `posture` the posture term.
  JointVector Step(const JointVector& q, bool lower, bool with_posture) const {
    const scenes::HumanoidPose pose = body_.ForwardKinematics(q);
    const Eigen::Vector3d e_p = target_.p_W - body_.PalmPosition_W(pose, side_);
    const Eigen::Vector3d n = body_.PalmNormal_W(pose, side_);
    const Eigen::Matrix<double, 3, kNumJoints> Jp_full = body_.PalmJacobian(pose, side_);
    const Eigen::Matrix<double, 3, kNumJoints> Jw_full = body_.PalmAngularJacobian(pose, side_);
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
    Tasks t;
    for (int k = 0; k < kDof; ++k) {
      t.Jp0.col(k) = Jp_full.col(index_[k]);
      t.Jn0.col(k) = across * Jw_full.col(index_[k]);  // only rotations across the normal turn it
    }
    const double e_norm = e_p.norm();
    t.e_step = e_norm > kMaxTravel ? Eigen::Vector3d(e_p * (kMaxTravel / e_norm)) : e_p;
    DofVector active;
    const DofVector dq_p = PositionStep(q, t, &active);
    DofVector dq = dq_p;
    if (lower) dq += LowerStep(q, t, n, dq_p, active, Posture(q, with_posture));
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > kMaxJointStep) dq *= kMaxJointStep / biggest;
    return body_.Clamp(q + Expand(dq));
  }

 private:
  // The tasks' Jacobians over the solver's joints (the normal's: rotations across it) and the
  // position step asked for.
  struct Tasks {
    TaskJacobian Jp0, Jn0;
    Eigen::Vector3d e_step;
  };

  // Position first. Joints its step would push past a limit are frozen there, and the step solved
  // again without them. The arm tries alone first; the (weighted) torso joins only when the arm
  // cannot make the step (out of reach, or at its limits). *active: the joints left free.
  DofVector PositionStep(const JointVector& q, const Tasks& t, DofVector* active) const {
    DofVector dq_p;
    auto position_step = [&](const DofVector& joints) {
      *active = joints;
      for (int pass = 0; pass <= kDof; ++pass) {
        const TaskJacobian Jp = t.Jp0 * active->asDiagonal();
        dq_p = active->asDiagonal() * (DampedPinv<3>(Jp, o_.damping) * t.e_step);
        if (!Freeze(q, dq_p, *active)) break;
      }
      return (t.e_step - t.Jp0 * dq_p).norm();  // what the linearised step leaves undone
    };
    DofVector arm_only = weight_;
    arm_only.head<3>().setZero();
    if (position_step(arm_only) > kArmShortfall * t.e_step.norm() + 1e-6 && weight_.head<3>().any()) {
      position_step(weight_);
    }
    return dq_p;
  }

  // Posture: a pull toward rest (once per solve) and, every iteration, a push out of the margin near
  // each joint limit, so that the tasks keep room to move instead of pinning a joint.
  DofVector Posture(const JointVector& q, bool with_posture) const {
    DofVector posture = DofVector::Zero();
    for (int k = 0; k < kDof; ++k) {
      const int j = index_[k];
      if (with_posture) posture[k] = o_.posture_gain * (body_.rest()[j] - q[j]);
      const double lo = body_.lower_limits()[j], hi = body_.upper_limits()[j];
      const double margin = kLimitMargin * (hi - lo);
      if (q[j] - lo < margin) posture[k] += kLimitPush * (margin - (q[j] - lo));
      if (hi - q[j] < margin) posture[k] -= kLimitPush * (margin - (hi - q[j]));
    }
    return posture;
  }

  // The palm normal in the position task's null space (turned by the arm), then the posture in the
  // null space of both, over the joints these would not push past a limit. The arm alone turns the
  // palm (its six joints suffice for position and normal; the torso is for reach), then the posture
  // pulls every joint toward rest without disturbing either task.
  DofVector LowerStep(const JointVector& q, const Tasks& t, const Eigen::Vector3d& n, const DofVector& dq_p,
                      const DofVector& active, const DofVector& posture) const {
    Eigen::Vector3d e_n = Eigen::Vector3d::Zero();
    if (target_.normal_W) {
      const Eigen::Vector3d axis = n.cross(*target_.normal_W);
      if (axis.norm() > 1e-12) e_n = axis.normalized() * std::min(AngleBetweenUnit(n, *target_.normal_W), kMaxTurn);
    }
    // The posture of the arm is resolved by the arm alone (else the torso would twist to rest the
    // wrist); the torso's, with the arm making up for it.
    auto null_space = [&](const DofVector& joints) {
      const auto S = joints.asDiagonal();
      Eigen::Matrix<double, 6, kDof> A;
      A << t.Jp0 * S, (target_.normal_W ? TaskJacobian(t.Jn0 * S) : TaskJacobian(TaskJacobian::Zero()));
      return DofMatrix(DofMatrix::Identity() - DampedPinv<6>(A, o_.damping) * A);
    };
    DofVector arm_posture = posture, torso_posture = posture;
    arm_posture.head<3>().setZero();
    torso_posture.tail<kDof - 3>().setZero();
    DofVector lower_active = active, dq_l = DofVector::Zero();
    for (int pass = 0; pass <= kDof; ++pass) {
      DofVector arm = lower_active;
      arm.head<3>().setZero();
      DofVector z = DofVector::Zero();
      if (target_.normal_W) {
        const TaskJacobian Jp = t.Jp0 * arm.asDiagonal(), Jn = t.Jn0 * arm.asDiagonal();
        const DofMatrix N = DofMatrix::Identity() - DampedPinv<3>(Jp, o_.damping) * Jp;
        z = arm.asDiagonal() * (DampedPinv<3>(TaskJacobian(Jn * N), o_.normal_damping) * (e_n - t.Jn0 * dq_p));
      }
      const auto S = lower_active.asDiagonal();
      dq_l = z + arm.asDiagonal() * (null_space(arm) * (arm.asDiagonal() * arm_posture)) +
             S * (null_space(lower_active) * (S * torso_posture));
      if (!Freeze(q + Expand(dq_p), dq_l, lower_active)) break;
    }
    return dq_l;
  }

  // Freezes (zeroes the weight of) active joints that q + dq would take past a limit; true if any.
  bool Freeze(const JointVector& q, const DofVector& dq, DofVector& active) const {
    bool froze = false;
    for (int k = 0; k < kDof; ++k) {
      const int j = index_[k];
      const double q_new = q[j] + dq[k];
      if (active[k] != 0.0 && (q_new < body_.lower_limits()[j] || q_new > body_.upper_limits()[j])) {
        active[k] = 0.0;
        froze = true;
      }
    }
    return froze;
  }
  JointVector Expand(const DofVector& dq) const {
    JointVector out = JointVector::Zero();
    for (int k = 0; k < kDof; ++k) out[index_[k]] = dq[k];
    return out;
  }

  const scenes::Humanoid& body_;
  const scenes::Side side_;
  const PalmTarget& target_;
  const IkOptions& o_;
  int index_[kDof];
  DofVector weight_;
};

}  // namespace

bool IkOptions::IsValid(std::string* why) const {
  if (!(damping > 0 && normal_damping > 0 && max_iterations > 0 && tolerance_m > 0 && normal_tolerance_rad > 0 &&
        torso_weight > 0 && posture_gain >= 0 && blend >= 0 && blend <= 1)) {
    if (why) *why = "IK options: damping, iterations, tolerances and torso weight must be positive, blend in [0, 1]";
    return false;
  }
  return true;
}

IkResult SolvePalmIk(const scenes::Humanoid& body, const JointVector& q_start, scenes::Side side,
                     const PalmTarget& target, const IkOptions& o, IkJoints joints) {
  const PalmSolver solver(body, side, target, o, joints);
  IkResult r;
  r.q = body.Clamp(q_start);
  // At least one step: the posture term acts once per solve (a steady pull of posture_gain toward
  // rest), even when the tasks are already met.
  double last_normal_error = INFINITY;
  for (r.iterations = 1; r.iterations <= o.max_iterations; ++r.iterations) {
    r.q = solver.Step(r.q, true, r.iterations == 1);
    solver.Errors(r.q, r);
    if (r.error_m < o.tolerance_m && r.normal_error_rad < o.normal_tolerance_rad) break;
    // A normal the arm cannot meet (joint limits): stop pushing once it no longer improves.
    if (target.normal_W && r.normal_error_rad > last_normal_error - 1e-3) break;
    last_normal_error = r.normal_error_rad;
  }
  // The lower tasks may have held the palm off its target (a normal it cannot meet): position only.
  for (int k = 0; k < kPolishIterations; ++k) {
    solver.Errors(r.q, r);
    if (r.error_m < o.tolerance_m) break;
    r.q = solver.Step(r.q, false, false);
    ++r.iterations;
  }
  solver.Errors(r.q, r);
  return r;
}

IkResult SolveBodyIk(const scenes::Humanoid& body, const JointVector& q_prev, scenes::Side side,
                     const PalmTarget& target, const IkOptions& o) {
  const IkResult arm = SolvePalmIk(body, q_prev, side, target, o, IkJoints::kArm);
  const IkResult whole = SolvePalmIk(body, q_prev, side, target, o, IkJoints::kTorsoAndArm);
  const JointVector average = 0.5 * (arm.q + whole.q);
  const JointVector blended = q_prev + o.blend * (average - q_prev);
  return SolvePalmIk(body, blended, side, target, o, IkJoints::kTorsoAndArm);
}

}  // namespace eyecatch::motor
