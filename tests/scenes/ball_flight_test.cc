#include <cmath>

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

// An exposure of the first frame opens before the release: there the flight is the model run backwards
// with drag as without (the observer's model of a flight then holds from the first frame), so running
// the model forward from a time before the release lands on the release state, and the flight is
// continuous through it.
TEST(BallFlight, BeforeTheReleaseTheFlightIsTheModelRunBackwards) {
  for (const double drag : {0.0, 0.5}) {
    BallOptions ball;
    ball.drag_coefficient = drag;
    ball.launch.velocity = SolveLaunchVelocity(ball.launch.position, {0.3, -0.2, 1.1}, 1.2, BallFlight::Model(ball));
    ASSERT_TRUE(ball.launch.velocity);
    const BallFlight flight(ball, 2.0);
    for (const double t : {-0.01, -0.005}) {
      Eigen::Vector3d p = flight.PositionAt(t), v = flight.VelocityAt(t);
      EXPECT_GT((p - ball.launch.position).norm(), 0.5 * std::abs(t) * ball.launch.velocity->norm()) << drag;
      PropagateBallistic(flight.model(), -t, p, v);
      EXPECT_NEAR((p - ball.launch.position).norm(), 0.0, 1e-9) << drag << " " << t;
      EXPECT_NEAR((v - *ball.launch.velocity).norm(), 0.0, 1e-9) << drag << " " << t;
    }
    EXPECT_NEAR((flight.PositionAt(-1e-9) - flight.PositionAt(1e-9)).norm(), 0.0, 1e-7) << drag;
    EXPECT_NEAR((flight.VelocityAt(-1e-9) - flight.VelocityAt(1e-9)).norm(), 0.0, 1e-6) << drag;
  }
}

}  // namespace
}  // namespace eyecatch::scenes
