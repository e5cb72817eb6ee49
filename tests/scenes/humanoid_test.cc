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
