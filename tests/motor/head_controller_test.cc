#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/units.h"
#include "motor/head_controller.h"

namespace eyecatch::motor {
namespace {

TEST(HeadController, TakesTheGazeShiftBeyondTheDeadZone) {
  const HeadController c{HeadOptions{}};
  HeadState s = c.Initial({0, 0});
  c.OnProgram(s, 0.0, DirectionFromAzEl(DegToRad(15), 0));  // inside the 20 degree dead zone
  EXPECT_TRUE(s.log.empty());
  c.OnProgram(s, 0.0, DirectionFromAzEl(DegToRad(35), 0));  // 15 degrees beyond it
  ASSERT_EQ(s.log.size(), 1u);
  EXPECT_NEAR(RadToDeg(s.log[0].amplitude_rad), 15.0, 1e-9);
  EXPECT_NEAR(RadToDeg(c.Angles(s, 1.0).x()), 15.0, 1e-9);
  EXPECT_NEAR(s.log[0].end_s - s.log[0].onset_s, 0.4, 1e-12);
  // Peak velocity 1.875 A / T: 4.7 per second, inside the 4-8 per second band.
  const double peak = s.q.Velocity(0.2).norm() / s.log[0].amplitude_rad;
  EXPECT_GT(peak, 4.0);
  EXPECT_LT(peak, 8.0);
}

TEST(HeadController, AnglesAreDonders) {
  for (double qz : {-0.7, 0.0, 0.4}) {
    for (double qy : {-0.5, 0.3}) {
      const Eigen::Vector2d q(qz, qy);
      EXPECT_NEAR((HeadController::AnglesOf(HeadController::Direction(q)) - q).norm(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace eyecatch::motor
