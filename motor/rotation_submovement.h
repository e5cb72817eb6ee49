#pragma once
// Eq. (3) for rotations: an orientation as a superposition of submovements, each a rotation about a
// fixed axis whose angle follows a bell (Eq. 2 or the late-peaked one of motor/submovement.h),
//   R(t) = Exp(w_n P_n(t)) ... Exp(w_1 P_1(t)) R_0,
// with the world-frame rotation vector of a new submovement toward the destination R_i taken from the
// previous submovement's destination, not from the current orientation:
//   w_i = Log(R_i R_{i-1}^T).
// When all have ended R = Exp(w_n) ... Exp(w_1) R_0 = R_n exactly, however they overlapped; a single
// submovement turns along the geodesic. Later submovements act after (to the left of) earlier ones, so
// the angular velocity (world) is the sum of the bells, each carried by the rotations that follow it:
//   omega_W(t) = sum_i Exp(w_n P_n) ... Exp(w_{i+1} P_{i+1}) w_i v_i(t).

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motor/submovement.h"

namespace eyecatch::motor {

struct RotationSubmovement {
  double t0_s = 0.0;
  double tf_s = 0.0;
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // axis times angle (rad), world frame
  Profile profile = Profile::kMinJerk;
};

class RotationSubmovementSequence {
 public:
  explicit RotationSubmovementSequence(const Eigen::Matrix3d& R0 = Eigen::Matrix3d::Identity())
      : origin_(R0), destination_(R0) {}

  // Starts a submovement at t0 lasting `duration` toward the orientation R_dest.
  const RotationSubmovement& MoveTo(double t0, double duration, const Eigen::Matrix3d& R_dest,
                                    Profile profile = Profile::kMinJerk) {
    const Eigen::AngleAxisd step(R_dest * destination_.transpose());
    RotationSubmovement s{t0, t0 + duration, step.axis() * step.angle(), profile};
    destination_ = R_dest;
    submovements_.push_back(s);
    return submovements_.back();
  }

  Eigen::Matrix3d Orientation(double t) const {
    Eigen::Matrix3d R = origin_;
    for (const auto& s : submovements_) R = Step(s, t) * R;
    return R;
  }

  Eigen::Vector3d AngularVelocity_W(double t) const {
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
    for (const auto& s : submovements_) {
      // Earlier terms are carried by this submovement's rotation so far.
      omega = Step(s, t) * omega + s.w_W * ProfileVelocity(s.profile, s.t0_s, s.tf_s, t);
    }
    return omega;
  }

  bool Moving(double t) const {
    for (const auto& s : submovements_) {
      if (t > s.t0_s && t < s.tf_s) return true;
    }
    return false;
  }

  const Eigen::Matrix3d& origin() const { return origin_; }
  const Eigen::Matrix3d& destination() const { return destination_; }
  const std::vector<RotationSubmovement>& submovements() const { return submovements_; }

 private:
  static Eigen::Matrix3d Step(const RotationSubmovement& s, double t) {
    const double angle = s.w_W.norm();
    if (angle == 0.0) return Eigen::Matrix3d::Identity();
    const double p = ProfilePosition(s.profile, s.t0_s, s.tf_s, t);
    return Eigen::AngleAxisd(angle * p, s.w_W / angle).toRotationMatrix();
  }

  Eigen::Matrix3d origin_;
  Eigen::Matrix3d destination_;
  std::vector<RotationSubmovement> submovements_;
};

// The smallest rotation that carries the unit direction a onto the unit direction b (about a x b;
// for opposite directions, about any axis normal to a).
Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace eyecatch::motor
