#include <gtest/gtest.h>

#include "scenes/ball_flight.h"
#include "scenes/scene_loader.h"
#include "scenes/trial_variation.h"

namespace eyecatch::scenes {
namespace {

TEST(TrialVariation, DrawsFromTheRangesAsAPureFunctionOfSeedAndIndex) {
  Scene base = LoadSceneText(
      "ball:\n  launch:\n    target: [0.3, -0.2, 1.1]\nvary:\n  flight_time_s: [1.0, 1.4]\n  target_offset_m: [0.1, 0.1, 0.1]\n",
      "v.yaml");
  const Scene a = VaryScene(base, 3), b = VaryScene(base, 3), c = VaryScene(base, 4);
  EXPECT_EQ(ToYaml(a), ToYaml(b));
  EXPECT_NE(ToYaml(a), ToYaml(c));
  EXPECT_GE(a.ball.launch.flight_time_s, 1.0);
  EXPECT_LE(a.ball.launch.flight_time_s, 1.4);
  EXPECT_LE((*a.ball.launch.target - *base.ball.launch.target).cwiseAbs().maxCoeff(), 0.1);
  // The drawn velocity reaches the drawn target at the drawn time.
  const BallFlight flight(a.ball, 3.0);
  EXPECT_NEAR((flight.PositionAt(a.ball.launch.flight_time_s) - *a.ball.launch.target).norm(), 0.0, 1e-9);
  EXPECT_NE(a.seed, c.seed);
  // A setting that changes something else keeps the throw (paired sweeps).
  Scene other = base;
  other.perception.acuity_arcmin = 8;
  EXPECT_EQ(*VaryScene(other, 3).ball.launch.velocity, *a.ball.launch.velocity);
}

}  // namespace
}  // namespace eyecatch::scenes
