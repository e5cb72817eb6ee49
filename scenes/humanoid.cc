#include "scenes/humanoid.h"

#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::scenes {
namespace {

constexpr double kHipHeight = 0.95;
constexpr double kNeckHeight = 0.50;
constexpr double kShoulderY = 0.19, kShoulderZ = 0.46;
constexpr double kUpperArm = 0.30, kForearm = 0.27;
const Eigen::Vector3d kPalm_H(0.03, 0.0, -0.08);

enum class Axis { kX, kY, kZ };

struct JointDef {
  Joint joint;
  Axis axis;
  double sign;
};

struct LinkDef {
  Link link;
  Link parent;  // kPelvis for the pelvis itself (fixed to the world)
  Eigen::Vector3d offset_P;
  std::vector<JointDef> joints;  // applied in order after the offset
};

const std::vector<LinkDef>& Links() {
  static const std::vector<LinkDef> links = {
      {kPelvis, kPelvis, Eigen::Vector3d::Zero(), {}},
      {kTorso, kPelvis, Eigen::Vector3d::Zero(),
       {{kTorsoYaw, Axis::kZ, 1}, {kTorsoPitch, Axis::kY, 1}, {kTorsoRoll, Axis::kX, 1}}},
      {kHead, kTorso, {0, 0, kNeckHeight}, {{kNeckYaw, Axis::kZ, 1}, {kNeckPitch, Axis::kY, 1}}},
      {kRUpperArm, kTorso, {0, -kShoulderY, kShoulderZ},
       {{kRShoulderFlex, Axis::kY, -1}, {kRShoulderAbd, Axis::kX, -1}, {kRShoulderRot, Axis::kZ, 1}}},
      {kRForearm, kRUpperArm, {0, 0, -kUpperArm}, {{kRElbow, Axis::kY, -1}, {kRPronation, Axis::kZ, 1}}},
      {kRHand, kRForearm, {0, 0, -kForearm}, {{kRWristFlex, Axis::kY, -1}, {kRWristDev, Axis::kX, -1}}},
      {kLUpperArm, kTorso, {0, kShoulderY, kShoulderZ},
       {{kLShoulderFlex, Axis::kY, -1}, {kLShoulderAbd, Axis::kX, 1}, {kLShoulderRot, Axis::kZ, -1}}},
      {kLForearm, kLUpperArm, {0, 0, -kUpperArm}, {{kLElbow, Axis::kY, -1}, {kLPronation, Axis::kZ, -1}}},
      {kLHand, kLForearm, {0, 0, -kForearm}, {{kLWristFlex, Axis::kY, -1}, {kLWristDev, Axis::kX, 1}}},
  };
  return links;
}

Eigen::Matrix3d Elementary(Axis axis, double angle) {
  switch (axis) {
    case Axis::kX: return RotX(angle);
    case Axis::kY: return RotY(angle);
    case Axis::kZ: return RotZ(angle);
  }
  return Eigen::Matrix3d::Identity();
}

Eigen::Vector3d UnitAxis(Axis axis) {
  return axis == Axis::kX ? Eigen::Vector3d::UnitX() : axis == Axis::kY ? Eigen::Vector3d::UnitY()
                                                                        : Eigen::Vector3d::UnitZ();
}

}  // namespace

Link ParentLink(Link link) {
  for (const LinkDef& def : Links()) {
    if (def.link == link) return def.parent;
  }
  return kPelvis;
}

const char* LinkName(Link link) {
  static constexpr std::array<const char*, kNumLinks> kNames = {
      "pelvis", "torso", "head", "r_upper_arm", "r_forearm", "r_hand", "l_upper_arm", "l_forearm", "l_hand"};
  return kNames.at(link);
}

Humanoid::Humanoid(const CharacterOptions& c) {
  X_WPelvis_ = Eigen::Translation3d(c.position + Eigen::Vector3d(0, 0, kHipHeight)) *
               Eigen::AngleAxisd(DegToRad(c.yaw_deg), Eigen::Vector3d::UnitZ());
  X_HE0_ = Eigen::Isometry3d(Eigen::Translation3d(0.08, 0.0, 0.13));

  auto deg = [](double d) { return DegToRad(d); };
  lower_.setZero();
  upper_.setZero();
  auto limit = [&](Joint j, double lo, double hi) { lower_[j] = deg(lo), upper_[j] = deg(hi); };
  limit(kTorsoYaw, -40, 40);
  limit(kTorsoPitch, -10, 40);
  limit(kTorsoRoll, -20, 20);
  limit(kNeckYaw, -80, 80);
  limit(kNeckPitch, -50, 60);
  for (int side = 0; side < 2; ++side) {
    const int o = side == 0 ? kRShoulderFlex : kLShoulderFlex;
    limit(Joint(o + 0), -50, 170);   // flexion
    limit(Joint(o + 1), -20, 150);   // abduction
    limit(Joint(o + 2), -90, 90);    // axial rotation
    limit(Joint(o + 3), 0, 145);     // elbow
    limit(Joint(o + 4), -10, 160);   // pronation, from the palm-forward anatomical position
    limit(Joint(o + 5), -70, 70);    // wrist flexion
    limit(Joint(o + 6), -30, 30);    // wrist deviation
  }
  rest_.setZero();
  for (int o : {kRShoulderFlex, kLShoulderFlex}) {
    rest_[o + 0] = deg(35);  // upper arm somewhat forward
    rest_[o + 1] = deg(15);
    rest_[o + 3] = deg(70);  // elbow bent
    rest_[o + 4] = deg(30);  // forearm a little pronated
  }

  const Eigen::Vector3d z(0, 0, 1);
  auto cap = [&](Link l, Eigen::Vector3d a, Eigen::Vector3d b, double r, Material m) {
    shapes_.push_back({l, a, b, r, m});
  };
  // Pelvis link: hips and legs down to the feet (the pelvis does not move).
  cap(kPelvis, {0, -0.1, 0.02}, {0, 0.1, 0.02}, 0.12, Material::kTrousers);
  for (double y : {-0.1, 0.1}) {
    cap(kPelvis, {0, y, 0}, {0, y, -0.87}, 0.075, Material::kTrousers);
    cap(kPelvis, {0.0, y, -0.91}, {0.16, y, -0.91}, 0.04, Material::kTrousers);
  }
  // Torso: chest as two columns, shoulders, neck.
  for (double y : {-0.07, 0.07}) cap(kTorso, {0, y, 0.12}, {0, y, 0.38}, 0.12, Material::kShirt);
  cap(kTorso, {0, -kShoulderY, kShoulderZ - 0.02}, {0, kShoulderY, kShoulderZ - 0.02}, 0.06, Material::kShirt);
  cap(kTorso, {-0.01, 0, 0.40}, {-0.01, 0, kNeckHeight + 0.04}, 0.05, Material::kSkin);
  // Head: a sphere around the eyes' centre of rotation.
  cap(kHead, {0, 0, 0.12}, {0, 0, 0.12}, 0.105, Material::kSkin);
  for (Link upper : {kRUpperArm, kLUpperArm}) cap(upper, {0, 0, 0}, {0, 0, -kUpperArm + 0.02}, 0.05, Material::kShirt);
  for (Link fore : {kRForearm, kLForearm}) cap(fore, {0, 0, 0}, {0, 0, -kForearm + 0.02}, 0.04, Material::kSkin);
  for (Link hand : {kRHand, kLHand}) cap(hand, {0, 0, -0.03}, {0, 0, -0.11}, 0.035, Material::kSkin);
  (void)z;
}

HumanoidPose Humanoid::ForwardKinematics(const JointVector& q) const {
  HumanoidPose pose;
  for (const LinkDef& def : Links()) {
    Eigen::Isometry3d X = def.link == kPelvis ? X_WPelvis_ : pose.X_WL[def.parent];
    X.translate(def.offset_P);
    for (const JointDef& j : def.joints) {
      pose.axis_W[j.joint] = X.linear() * UnitAxis(j.axis) * j.sign;
      pose.origin_W[j.joint] = X.translation();
      X.linear() = X.linear() * Elementary(j.axis, j.sign * q[j.joint]);
    }
    pose.X_WL[def.link] = X;
  }
  return pose;
}

JointVector Humanoid::Clamp(const JointVector& q) const { return q.cwiseMax(lower_).cwiseMin(upper_); }

Eigen::Vector3d Humanoid::HeadCentre_W(const HumanoidPose& pose) const {
  return pose.X_WL[kHead] * Eigen::Vector3d(0, 0, 0.12);
}

Eigen::Vector3d Humanoid::PalmPosition_W(const HumanoidPose& pose, Side side) const {
  return pose.X_WL[HandLink(side)] * kPalm_H;
}

Eigen::Vector3d Humanoid::PalmNormal_W(const HumanoidPose& pose, Side side) const {
  return pose.X_WL[HandLink(side)].linear() * Eigen::Vector3d::UnitX();
}

Eigen::Vector3d Humanoid::ShoulderPosition_W(const HumanoidPose& pose, Side side) const {
  return pose.origin_W[side == Side::kRight ? kRShoulderFlex : kLShoulderFlex];
}

double Humanoid::ArmReach() const { return kUpperArm + kForearm + kPalm_H.norm(); }

Eigen::Matrix<double, 3, kNumJoints> Humanoid::PalmJacobian(const HumanoidPose& pose, Side side) const {
  Eigen::Matrix<double, 3, kNumJoints> J = Eigen::Matrix<double, 3, kNumJoints>::Zero();
  const Eigen::Vector3d p = PalmPosition_W(pose, side);
  const int first_arm = side == Side::kRight ? kRShoulderFlex : kLShoulderFlex;
  auto column = [&](int j) { J.col(j) = pose.axis_W[j].cross(p - pose.origin_W[j]); };
  for (int j = kTorsoYaw; j <= kTorsoRoll; ++j) column(j);
  for (int j = first_arm; j < first_arm + kArmJoints; ++j) column(j);
  return J;
}

Eigen::Matrix<double, 3, kNumJoints> Humanoid::PalmAngularJacobian(const HumanoidPose& pose, Side side) const {
  Eigen::Matrix<double, 3, kNumJoints> J = Eigen::Matrix<double, 3, kNumJoints>::Zero();
  const int first_arm = side == Side::kRight ? kRShoulderFlex : kLShoulderFlex;
  for (int j = kTorsoYaw; j <= kTorsoRoll; ++j) J.col(j) = pose.axis_W[j];
  for (int j = first_arm; j < first_arm + kArmJoints; ++j) J.col(j) = pose.axis_W[j];
  return J;
}

}  // namespace eyecatch::scenes
