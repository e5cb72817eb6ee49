#pragma once
// The kinematic humanoid: pelvis fixed over the feet, a torso on a 3-DoF hip joint, a head on a 2-DoF
// neck obeying Donders' law (R_TH = Rz(qz) Ry(qy), no torsion), and two arms with 3-DoF shoulders, an
// elbow, forearm rotation (pronation: the palm turns toward the body's midline; 0 is the anatomical
// position, palm forward) and a 2-DoF wrist. Each link frame has x forward, y left, z up in the rest pose (standing, arms
// hanging, palms forward). Forward kinematics gives every link pose and every joint's world axis, from
// which palm Jacobians follow exactly (J_i = a_i x (p - o_i) for revolute joint i).
//
// Rest-pose layout (metres, link frames): hips 0.95 above the feet; neck base 0.50 above the hips;
// shoulders at (0, +-0.19, 0.46) in the torso; upper arm 0.30, forearm 0.27; palm centre (0.03, 0,
// -0.08) in the hand with its normal along +x; eye centre of rotation (0.08, 0, 0.13) in the head.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "scenes/scene.h"

namespace eyecatch::scenes {

enum Joint : int {
  kTorsoYaw, kTorsoPitch, kTorsoRoll,  // pitch > 0 leans forward
  kNeckYaw, kNeckPitch,                // pitch > 0 looks down
  kRShoulderFlex, kRShoulderAbd, kRShoulderRot, kRElbow, kRPronation, kRWristFlex, kRWristDev,
  kLShoulderFlex, kLShoulderAbd, kLShoulderRot, kLElbow, kLPronation, kLWristFlex, kLWristDev,
  kNumJoints
};

inline constexpr int kArmJoints = 7;  // per arm, from the shoulder's flexion on

enum Link : int { kPelvis, kTorso, kHead, kRUpperArm, kRForearm, kRHand, kLUpperArm, kLForearm, kLHand, kNumLinks };

// The link tree, root first: each link's parent (kPelvis for the pelvis itself, the root fixed to the
// world) and its name ("pelvis", "torso", "head", "r_upper_arm", "r_forearm", "r_hand", "l_...").
// A link's parent comes before it in this order.
Link ParentLink(Link link);
const char* LinkName(Link link);

enum class Material : int { kShirt, kSkin, kTrousers };

struct Capsule {
  Link link;
  Eigen::Vector3d a_L, b_L;  // segment ends in the link frame (equal ends: a sphere)
  double radius;
  Material material;
};

using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

struct HumanoidPose {
  std::array<Eigen::Isometry3d, kNumLinks> X_WL;
  std::array<Eigen::Vector3d, kNumJoints> axis_W;    // unit rotation axis of each joint
  std::array<Eigen::Vector3d, kNumJoints> origin_W;  // a point on it
};

class Humanoid {
 public:
  explicit Humanoid(const CharacterOptions& character);

  HumanoidPose ForwardKinematics(const JointVector& q) const;

  const JointVector& lower_limits() const { return lower_; }
  const JointVector& upper_limits() const { return upper_; }
  const JointVector& rest() const { return rest_; }  // the ready-to-catch posture the IK is pulled to
  JointVector Clamp(const JointVector& q) const;

  // The eye's centre of rotation and primary orientation in the head frame.
  const Eigen::Isometry3d& X_HE0() const { return X_HE0_; }
  Eigen::Vector3d HeadCentre_W(const HumanoidPose& pose) const;
  Eigen::Vector3d PalmPosition_W(const HumanoidPose& pose, Side side) const;
  Eigen::Vector3d PalmNormal_W(const HumanoidPose& pose, Side side) const;
  // d p_palm / d q (3 x kNumJoints): non-zero only for the torso and that arm.
  Eigen::Matrix<double, 3, kNumJoints> PalmJacobian(const HumanoidPose& pose, Side side) const;
  // The hand's angular velocity per joint rate (3 x kNumJoints): the joint axes of the torso and that arm.
  Eigen::Matrix<double, 3, kNumJoints> PalmAngularJacobian(const HumanoidPose& pose, Side side) const;
  Eigen::Vector3d ShoulderPosition_W(const HumanoidPose& pose, Side side) const;
  double ArmReach() const;  // shoulder to palm, arm straight

  const std::vector<Capsule>& shapes() const { return shapes_; }
  static Link HandLink(Side side) { return side == Side::kRight ? kRHand : kLHand; }

 private:
  Eigen::Isometry3d X_WPelvis_;
  Eigen::Isometry3d X_HE0_;
  JointVector lower_, upper_, rest_;
  std::vector<Capsule> shapes_;
};

}  // namespace eyecatch::scenes
