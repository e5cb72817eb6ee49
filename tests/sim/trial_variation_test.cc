#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "scenes/ball_flight.h"
#include "scenes/scene_loader.h"
#include "scenes/trial_variation.h"
#include "sim/stage_options.h"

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

TEST(TrialVariation, WorldAppearanceIsDrawnPerTrialWithinItsRanges) {
  const std::string throw_yaml =
      "ball:\n  launch:\n    target: [0.3, -0.2, 1.1]\nvary:\n  flight_time_s: [1.0, 1.4]\n"
      "  ball_color_jitter: 0.1\n  sun_intensity: [0.4, 1.1]\n";
  const Scene plain = LoadSceneText(throw_yaml, "v.yaml");
  const Scene base = LoadSceneText(
      throw_yaml + "  ground_color_jitter: 0.3\n  wall_color_jitter: 0.5\n  texture_scale: [0.5, 2.0]\n"
                   "world:\n  wall_color: [1.8, 0.2, 1.0]\n",
      "v.yaml");
  bool ground_differs = false, wall_differs = false, scale_differs = false;
  const Scene first = VaryScene(base, 0);
  for (std::uint64_t i = 0; i < 40; ++i) {
    const Scene a = VaryScene(base, i);
    // A pure function of (seed, index).
    EXPECT_EQ(ToYaml(a), ToYaml(VaryScene(base, i)));
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(a.world.ground_color[k] - 1.0), 0.3);
      // +- 0.5 around the scene's colour, clamped to the key's range [0, 2].
      EXPECT_LE(std::abs(a.world.wall_color[k] - base.world.wall_color[k]), 0.5);
      EXPECT_GE(a.world.wall_color[k], 0.0);
      EXPECT_LE(a.world.wall_color[k], 2.0);
    }
    EXPECT_GE(a.world.texture_scale, 0.5);
    EXPECT_LE(a.world.texture_scale, 2.0);
    ground_differs |= a.world.ground_color != first.world.ground_color;
    wall_differs |= a.world.wall_color != first.world.wall_color;
    scale_differs |= a.world.texture_scale != first.world.texture_scale;
    // The draws are echoed in the trial's scene.yaml: it reloads to them.
    const Scene echo = LoadSceneText(ToYaml(a), "trial.yaml");
    EXPECT_EQ(echo.world.ground_color, a.world.ground_color);
    EXPECT_EQ(echo.world.wall_color, a.world.wall_color);
    EXPECT_EQ(echo.world.texture_scale, a.world.texture_scale);
    // The new ranges do not reshuffle the older draws: the same throw, ball and light.
    const Scene p = VaryScene(plain, i);
    EXPECT_EQ(*a.ball.launch.velocity, *p.ball.launch.velocity);
    EXPECT_EQ(a.ball.color, p.ball.color);
    EXPECT_EQ(a.light.sun_intensity, p.light.sun_intensity);
    EXPECT_EQ(a.seed, p.seed);
    // Without world ranges, the world is the scene's.
    EXPECT_EQ(p.world.ground_color, plain.world.ground_color);
    EXPECT_EQ(p.world.wall_color, plain.world.wall_color);
    EXPECT_EQ(p.world.texture_scale, plain.world.texture_scale);
  }
  EXPECT_TRUE(ground_differs && wall_differs && scale_differs);
  // Clamped at the range's ends: the red channel starts at 1.8, +-0.5 reaches 2 in some trial.
  bool clamped = false;
  for (std::uint64_t i = 0; i < 40; ++i) clamped |= VaryScene(base, i).world.wall_color[0] == 2.0;
  EXPECT_TRUE(clamped);
}

}  // namespace
}  // namespace eyecatch::scenes

namespace eyecatch::sim {
namespace {

// The observer is told the scene's nominal ball and the ranges trials draw it from, never a trial's
// drawn radius or colour: the detector and the tracker's model get the nominal values, the radius's
// range enters the depth covariance and the colour's widens what counts as the ball's colour.
TEST(TrialVariation, TheObserverKnowsTheNominalBallAndTheRangesNotTheDraw) {
  const scenes::Scene base = scenes::LoadSceneText(
      "ball:\n  radius_m: 0.035\n  drag_coefficient: 0.5\n  color: [1.0, 0.45, 0.05]\nvary:\n  ball_radius_m: [0.03, 0.045]\n"
      "  ball_color_jitter: 0.1\n", "v.yaml");
  const scenes::Scene trial = scenes::VaryScene(base, 2);
  ASSERT_NE(trial.ball.radius_m, base.ball.radius_m);
  ASSERT_NE(trial.ball.color, base.ball.color);
  const perception::DetectorOptions o = DetectorOptionsFor(trial);
  EXPECT_EQ(o.ball_radius_m, 0.035);
  EXPECT_EQ(o.ball_color, base.ball.color);
  EXPECT_EQ(o.radius_min_m, 0.03);
  EXPECT_EQ(o.radius_max_m, 0.045);
  EXPECT_EQ(o.color_jitter, 0.1);
  EXPECT_GT(TrackerOptionsFor(base).model.drag_k, 0.0);
  EXPECT_EQ(TrackerOptionsFor(trial).model.drag_k, TrackerOptionsFor(base).model.drag_k);
  // A varied scene's own variation keeps the first nominal ball.
  EXPECT_EQ(scenes::VaryScene(trial, 5).known_ball().radius_m, 0.035);
  // Without vary, the scene's ball is what the observer knows.
  EXPECT_EQ(DetectorOptionsFor(base).ball_radius_m, base.ball.radius_m);
  // Every range the scene accepts is one the detector accepts (the widest jitter too).
  const scenes::Scene widest = scenes::LoadSceneText("vary:\n  ball_color_jitter: 1.0\n  ball_radius_m: [0.005, 0.5]\n", "w.yaml");
  std::string why;
  EXPECT_TRUE(DetectorOptionsFor(scenes::VaryScene(widest, 0)).IsValid(&why)) << why;
}

}  // namespace
}  // namespace eyecatch::sim
