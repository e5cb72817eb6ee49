#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/rotation.h"
#include "core/units.h"
#include "motor/head_controller.h"

namespace eyecatch::motor {
namespace {

TEST(HeadController, TakesTheGazeShiftBeyondTheDeadZone) {
  const HeadController c{HeadOptions{}};
  HeadState s = c.Initial({0, 0});
  c.OnProgram(s, 0.0, DirectionFromAzEl(DegToRad(15), 0));  // inside the 20 degree dead zone: Eq. (4) gives 0
  EXPECT_TRUE(s.log.empty());
  c.OnProgram(s, 0.0, DirectionFromAzEl(DegToRad(35), 0));  // 15 degrees beyond it
  ASSERT_EQ(s.log.size(), 1u);
  EXPECT_NEAR(RadToDeg(s.log[0].amplitude_rad), 15.0, 1e-9);
  EXPECT_NEAR(RadToDeg(c.Angles(s, 1.0).x()), 15.0, 1e-9);
  EXPECT_NEAR(s.log[0].end_s - s.log[0].onset_s, 0.4, 1e-12);
}

TEST(HeadController, SubmovementVectorIsEquationFive) {
  // b = (exp([w] xi) - I) h_{i-1}, w = h x g / |h x g|, from the previous destination h_{i-1}.
  const HeadController c{HeadOptions{}};
  HeadState s = c.Initial({0.1, -0.2});
  const Eigen::Vector3d h0 = HeadController::Direction({0.1, -0.2});
  const Eigen::Vector3d g = DirectionFromAzEl(DegToRad(40), DegToRad(25));
  c.OnProgram(s, 0.0, g);
  const double xi = AngleBetween(h0, g) - DegToRad(20);
  const Eigen::Vector3d w = h0.cross(g).normalized();
  const Eigen::Vector3d b = (Eigen::AngleAxisd(xi, w).toRotationMatrix() - Eigen::Matrix3d::Identity()) * h0;
  ASSERT_EQ(s.gaze_T.submovements().size(), 1u);
  EXPECT_NEAR((s.gaze_T.submovements()[0].b - b).norm(), 0.0, 1e-12);
  // A second program while the first is under way starts from the first's destination.
  const Eigen::Vector3d h1 = s.gaze_T.destination();
  const Eigen::Vector3d g2 = DirectionFromAzEl(DegToRad(70), DegToRad(10));
  c.OnProgram(s, 0.2, g2);
  const double xi2 = AngleBetween(h1, g2) - DegToRad(20);
  const Eigen::Vector3d b2 =
      (Eigen::AngleAxisd(xi2, h1.cross(g2).normalized()).toRotationMatrix() - Eigen::Matrix3d::Identity()) * h1;
  EXPECT_NEAR((s.gaze_T.submovements()[1].b - b2).norm(), 0.0, 1e-12);
  // Once both have ended the head points at the last destination, 20 degrees short of the gaze.
  EXPECT_NEAR(RadToDeg(AngleBetween(HeadController::Direction(c.Angles(s, 2.0)), g2)), 20.0, 1e-9);
}

TEST(HeadController, PeakVelocityIsLinearInAmplitudeWithSlopeFourToEight) {
  for (double shift_deg : {30.0, 45.0, 60.0, 90.0}) {
    const HeadController c{HeadOptions{}};
    HeadState s = c.Initial({0, 0});
    c.OnProgram(s, 0.0, DirectionFromAzEl(DegToRad(shift_deg), 0));
    ASSERT_EQ(s.log.size(), 1u);
    double peak = 0.0;
    for (double t = 0.0; t <= 0.4; t += 0.001) peak = std::max(peak, c.AngularSpeed(s, t));
    const double slope = peak / s.log[0].amplitude_rad;  // 1.875 * 2 tan(xi/2) / xi / 0.4 s
    EXPECT_GT(slope, 4.0) << shift_deg;
    EXPECT_LT(slope, 8.0) << shift_deg;
    EXPECT_NEAR(slope, 1.875 * 2 * std::tan(s.log[0].amplitude_rad / 2) / s.log[0].amplitude_rad / 0.4, 0.01);
  }
}

TEST(HeadController, DondersLawNoTorsion) {
  // Two angles, R = Rz(qz) Ry(qy): the head's lateral axis stays horizontal in the torso frame, and
  // angles and direction invert each other.
  for (double qz : {-0.7, 0.0, 0.4, 1.2}) {
    for (double qy : {-0.5, 0.0, 0.3, 0.9}) {
      const Eigen::Vector2d q(qz, qy);
      EXPECT_NEAR((HeadController::AnglesOf(HeadController::Direction(q)) - q).norm(), 0.0, 1e-12);
      const Eigen::Matrix3d R = HeadController::Rotation(q);
      EXPECT_NEAR(R.col(1).z(), 0.0, 1e-15);
      EXPECT_NEAR((R.col(0) - HeadController::Direction(q)).norm(), 0.0, 1e-15);
    }
  }
  // Along a movement too.
  const HeadController c{HeadOptions{}};
  HeadState s = c.Initial({0.2, 0.3});
  c.OnProgram(s, 0.0, DirectionFromAzEl(-1.0, 0.6));
  for (double t = 0.0; t <= 0.4; t += 0.05) EXPECT_NEAR(HeadController::Rotation(c.Angles(s, t)).col(1).z(), 0.0, 1e-15);
}

TEST(HeadController, StaysInsideTheNeckLimits) {
  HeadOptions o;
  const HeadController c{o};
  HeadState s = c.Initial({0, 0});
  c.OnProgram(s, 0.0, DirectionFromAzEl(DegToRad(170), 0));  // far behind
  const Eigen::Vector2d q = c.Angles(s, 1.0);
  EXPECT_LE(q.x(), o.upper.x() + 1e-12);
  EXPECT_GE(q.x(), o.lower.x() - 1e-12);
  HeadOptions off;
  off.enabled = false;
  HeadState fixed = HeadController(off).Initial({0, 0});
  HeadController(off).OnProgram(fixed, 0.0, DirectionFromAzEl(1.0, 0));
  EXPECT_TRUE(fixed.log.empty());
}

}  // namespace
}  // namespace eyecatch::motor
