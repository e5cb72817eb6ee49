#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/units.h"
#include "motor/eye_in_head.h"

namespace eyecatch::motor {
namespace {

TEST(EyeInHead, GazeIsHeadPlusEyeInHead) {
  // Whatever the head does, within the range the eye turns so that the visual axis is the gaze.
  const Eigen::Vector3d gaze = DirectionFromAzEl(DegToRad(12), DegToRad(20));
  for (double head_az : {-0.3, 0.0, 0.25}) {
    for (double head_el : {-0.2, 0.1}) {
      const Eigen::Matrix3d R_WS = RotationFromAzEl(head_az, head_el);
      const EyeInHead e = EyeInHeadFor(R_WS, gaze, DegToRad(45));
      EXPECT_FALSE(e.at_range_limit);
      EXPECT_NEAR(((R_WS * e.R_SE).col(0) - gaze).norm(), 0.0, 1e-12);
      EXPECT_NEAR((e.R_SE.transpose() * e.R_SE - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(e.R_SE.col(1).z(), 0.0, 1e-15);  // no torsion about the socket's vertical
    }
  }
}

TEST(EyeInHead, HeadMovementIsCounterRotated) {
  // The head turns 10 degrees right: the eye turns 10 degrees left in the head.
  const Eigen::Vector3d gaze = DirectionFromAzEl(0.0, 0.0);
  const EyeInHead before = EyeInHeadFor(Eigen::Matrix3d::Identity(), gaze, DegToRad(45));
  const EyeInHead after = EyeInHeadFor(RotZ(DegToRad(-10)), gaze, DegToRad(45));
  EXPECT_NEAR(RadToDeg(AzElFromDirection(before.R_SE.col(0)).x()), 0.0, 1e-12);
  EXPECT_NEAR(RadToDeg(AzElFromDirection(after.R_SE.col(0)).x()), 10.0, 1e-12);
}

TEST(EyeInHead, OculomotorRangeLimitsTheEye) {
  const double range = DegToRad(45);
  const Eigen::Vector3d gaze = DirectionFromAzEl(DegToRad(70), DegToRad(10));
  const EyeInHead e = EyeInHeadFor(Eigen::Matrix3d::Identity(), gaze, range);
  EXPECT_TRUE(e.at_range_limit);
  EXPECT_NEAR(AngleBetween(e.R_SE.col(0), Eigen::Vector3d::UnitX()), range, 1e-12);
  // On the edge of the range, in the plane of the primary direction and the wanted gaze.
  EXPECT_NEAR(e.R_SE.col(0).dot(Eigen::Vector3d::UnitX().cross(gaze).normalized()), 0.0, 1e-12);
}

}  // namespace
}  // namespace eyecatch::motor
