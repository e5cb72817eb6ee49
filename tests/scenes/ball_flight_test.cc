#include <gtest/gtest.h>

#include "scenes/ball_flight.h"

namespace eyecatch::scenes {
namespace {

TEST(BallFlight, ReachesTheTargetAtTheFlightTime) {
  BallOptions ball;
  const Eigen::Vector3d target(0.3, -0.2, 1.1);
  ball.launch.velocity = SolveLaunchVelocity(ball.launch.position, target, 1.2, BallFlight::Model(ball));
  ASSERT_TRUE(ball.launch.velocity);
  const BallFlight flight(ball, 3.0);
  EXPECT_NEAR((flight.PositionAt(1.2) - target).norm(), 0.0, 1e-12);
  // Apex where the vertical velocity vanishes: t = vz / g.
  EXPECT_NEAR(flight.ApexTime(), ball.launch.velocity->z() / 9.81, 1e-12);
  EXPECT_NEAR(flight.VelocityAt(flight.ApexTime()).z(), 0.0, 1e-12);
}

TEST(BallFlight, WithDragTheSolveStillHitsTheTarget) {
  BallOptions ball;
  ball.drag_coefficient = 0.5;
  const Eigen::Vector3d target(0.3, -0.2, 1.1);
  ball.launch.velocity = SolveLaunchVelocity(ball.launch.position, target, 1.2, BallFlight::Model(ball));
  ASSERT_TRUE(ball.launch.velocity);
  const BallFlight flight(ball, 3.0);
  EXPECT_NEAR((flight.PositionAt(1.2) - target).norm(), 0.0, 1e-6);
  // Drag needs a faster release than vacuum.
  const auto vacuum = SolveLaunchVelocity(ball.launch.position, target, 1.2, BallisticParams{});
  EXPECT_GT(ball.launch.velocity->norm(), vacuum->norm());
}

}  // namespace
}  // namespace eyecatch::scenes
