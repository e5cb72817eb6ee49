#include <gtest/gtest.h>

#include "core/rotation.h"
#include "scenes/humanoid.h"

namespace eyecatch::scenes {
namespace {

TEST(Humanoid, RestLayout) {
  const Humanoid body{CharacterOptions{}};
  const HumanoidPose pose = body.ForwardKinematics(JointVector::Zero());
  // Standing straight, arms hanging: the eye 1.58 m up, the right palm at the right hip's side.
  const Eigen::Vector3d eye = pose.X_WL[kHead] * body.X_HE0().translation();
  EXPECT_NEAR(eye.z(), 0.95 + 0.50 + 0.13, 1e-12);
  const Eigen::Vector3d palm = body.PalmPosition_W(pose, Side::kRight);
  EXPECT_NEAR(palm.y(), -0.19, 1e-12);
  EXPECT_NEAR(palm.z(), 0.95 + 0.46 - 0.30 - 0.27 - 0.08, 1e-12);
  EXPECT_GT(body.PalmNormal_W(pose, Side::kRight).x(), 0.99);  // palm forward
}

// The tree motion.bvh is written from: parents first, and each link's origin fixed in its parent's
// frame whatever the posture (a BVH OFFSET).
TEST(Humanoid, LinkTreeHasParentsFirstAndFixedOffsets) {
  const Humanoid body{CharacterOptions{}};
  const HumanoidPose zero = body.ForwardKinematics(JointVector::Zero()), bent = body.ForwardKinematics(body.rest());
  EXPECT_EQ(ParentLink(kPelvis), kPelvis);
  EXPECT_STREQ(LinkName(kRHand), "r_hand");
  for (int l = 1; l < kNumLinks; ++l) {
    const Link parent = ParentLink(Link(l));
    EXPECT_LT(parent, l) << LinkName(Link(l));
    const Eigen::Vector3d offset_zero = zero.X_WL[parent].inverse() * zero.X_WL[l].translation();
    const Eigen::Vector3d offset_bent = bent.X_WL[parent].inverse() * bent.X_WL[l].translation();
    EXPECT_LT((offset_zero - offset_bent).norm(), 1e-12) << LinkName(Link(l));
  }
}

TEST(Humanoid, YawTurnsTheWholeBody) {
  CharacterOptions c;
  c.yaw_deg = 90;
  const Humanoid body{c};
  const HumanoidPose pose = body.ForwardKinematics(JointVector::Zero());
  EXPECT_NEAR(pose.X_WL[kHead].linear().col(0).y(), 1.0, 1e-12);  // facing +y
}

TEST(Humanoid, PalmJacobianMatchesFiniteDifferences) {
  const Humanoid body{CharacterOptions{}};
  JointVector q = body.rest();
  q[kTorsoPitch] = 0.2;
  q[kRShoulderAbd] = 0.4;
  for (Side side : {Side::kRight, Side::kLeft}) {
    const auto J = body.PalmJacobian(body.ForwardKinematics(q), side);
    for (int j = 0; j < kNumJoints; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      const Eigen::Vector3d d = (body.PalmPosition_W(body.ForwardKinematics(qp), side) -
                                 body.PalmPosition_W(body.ForwardKinematics(qm), side)) / 2e-6;
      EXPECT_NEAR((J.col(j) - d).norm(), 0.0, 1e-8) << "joint " << j;
    }
  }
}

TEST(Humanoid, PalmAngularJacobianMatchesFiniteDifferences) {
  // dR/dq_j R^T = [J_w,j]x for every joint of the torso and that arm (pronation included).
  const Humanoid body{CharacterOptions{}};
  JointVector q = body.rest();
  q[kTorsoYaw] = 0.1;
  q[kRShoulderRot] = 0.3;
  q[kRWristFlex] = -0.4;
  q[kLPronation] = 1.0;
  for (Side side : {Side::kRight, Side::kLeft}) {
    const auto J = body.PalmAngularJacobian(body.ForwardKinematics(q), side);
    const Link hand = Humanoid::HandLink(side);
    for (int j = 0; j < kNumJoints; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      const Eigen::Matrix3d W = (body.ForwardKinematics(qp).X_WL[hand].linear() - body.ForwardKinematics(qm).X_WL[hand].linear()) /
                                2e-6 * body.ForwardKinematics(q).X_WL[hand].linear().transpose();
      EXPECT_NEAR((J.col(j) - Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0))).norm(), 0.0, 1e-8) << "joint " << j;
    }
  }
}

TEST(Humanoid, FeetStayOnTheGroundAndTheHeadOnTheTorso) {
  CharacterOptions c;
  c.position = {1.0, -2.0, 0.0};
  c.yaw_deg = 30;
  const Humanoid body{c};
  const HumanoidPose rest = body.ForwardKinematics(JointVector::Zero());
  JointVector q = body.rest();
  q[kTorsoYaw] = 0.4, q[kTorsoPitch] = 0.3, q[kTorsoRoll] = -0.2, q[kNeckYaw] = 0.5, q[kNeckPitch] = -0.3;
  const HumanoidPose pose = body.ForwardKinematics(q);
  // The pelvis (and the legs and feet drawn on it) does not move.
  EXPECT_TRUE(pose.X_WL[kPelvis].isApprox(rest.X_WL[kPelvis], 1e-15));
  EXPECT_NEAR(pose.X_WL[kPelvis].translation().z(), 0.95, 1e-12);
  // The neck's base is fixed in the torso: the head only turns about it.
  const Eigen::Vector3d neck_T = pose.X_WL[kTorso].inverse() * pose.X_WL[kHead].translation();
  EXPECT_NEAR((neck_T - Eigen::Vector3d(0, 0, 0.50)).norm(), 0.0, 1e-12);
}

TEST(Humanoid, PronationTurnsThePalmTowardTheMidline) {
  const Humanoid body{CharacterOptions{}};
  JointVector q = JointVector::Zero();
  q[kRPronation] = 1.5707963267948966;
  q[kLPronation] = 1.5707963267948966;
  const HumanoidPose pose = body.ForwardKinematics(q);
  EXPECT_NEAR(body.PalmNormal_W(pose, Side::kRight).y(), 1.0, 1e-12);   // right palm faces left
  EXPECT_NEAR(body.PalmNormal_W(pose, Side::kLeft).y(), -1.0, 1e-12);   // left palm faces right
  EXPECT_LE(body.lower_limits()[kRPronation], 0.0);
  EXPECT_GE(body.upper_limits()[kRPronation], 2.5);
}

TEST(Humanoid, NeckFollowsDondersLaw) {
  // R = Rz(qz) Ry(qy): the head's lateral axis stays horizontal (no torsion) in any posture.
  const Humanoid body{CharacterOptions{}};
  JointVector q = JointVector::Zero();
  for (double qz : {-1.0, 0.3, 1.2}) {
    for (double qy : {-0.6, 0.2, 0.9}) {
      q[kNeckYaw] = qz, q[kNeckPitch] = qy;
      const Eigen::Matrix3d R = body.ForwardKinematics(q).X_WL[kHead].linear();
      EXPECT_NEAR(R.col(1).z(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace eyecatch::scenes
