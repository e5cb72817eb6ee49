// The ungated pooled search's last resort, the ball's evidence at its own scale against the local
// background (perception/matched_search.cc): a small ball in dim light, plainly visible, that the
// pooled boxes (wider than the ball: the noise asks for 9 x 9 at 40 e-) mix into the sky; and frames
// with no ball, where searching the whole image at four scales must not find one.

#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "core/fisheye_camera.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "tests/perception/measurement_score.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

using testing::OptionsFor;
using testing::ScoreOf;
using testing::TestWorld;

scenes::Scene DimScene(double light_level) {
  scenes::Scene s = scenes::DefaultScene();
  s.eye.light_level = light_level;
  s.eye.read_noise_e = 3.0;
  return s;
}

struct DimRig {
  explicit DimRig(double light_level = 40.0) : world(DimScene(light_level)) {}
  TestWorld world;
  FisheyeCamera camera = FisheyeCamera::FromFieldOfView(128, 128, DegToRad(90));
  DetectorOptions Options(bool matched) const {
    DetectorOptions o = OptionsFor(world.scene);
    o.sensor = {world.scene.eye.light_level, world.scene.eye.read_noise_e};
    if (!matched) o.matched_z = 0.0;
    return o;
  }
  BallDetector with{camera, Options(true)}, pooled_only{camera, Options(false)};

  // Frame i: the gaze a little below the horizon, turning 2 degrees a frame; the ball 1 m out, 25
  // degrees above the gaze, against the sky (about 2.5 px in radius).
  Eigen::Isometry3d Eye(int i) const { return world.Eye(DegToRad(-20.0 + 2.0 * i), DegToRad(-5.0)); }
  Eigen::Vector3d Ball(int i) const {
    return world.EyePosition() + Eye(i).linear() * Eigen::Vector3d(std::cos(DegToRad(25.0)), 0.0, std::sin(DegToRad(25.0)));
  }
};

TEST(MatchedSearch, FindsASmallBallInDimLightThatThePooledBoxesMiss) {
  DimRig rig;
  int measured = 0, inside = 0, pooled = 0;
  constexpr int kFrames = 20;
  for (int i = 0; i < kFrames; ++i) {
    const Eigen::Isometry3d X = rig.Eye(i);
    const render::Frame f = rig.world.Render(rig.camera, X, rig.Ball(i), static_cast<std::uint64_t>(i));
    const FrameInfo info(X, 0.0, static_cast<std::uint64_t>(i));
    pooled += rig.pooled_only.Detect(f.rgb.view(), info, std::nullopt).measurement.has_value();
    const Detection d = rig.with.Detect(f.rgb.view(), info, std::nullopt);
    if (!d.measurement) continue;
    ++measured;
    const testing::Score s = ScoreOf(*d.measurement, X.inverse() * rig.Ball(i));
    inside += s.direction_md <= 3.0 && s.depth_nd <= 3.0;
  }
  std::printf("pooled %d measured %d inside %d\n", pooled, measured, inside);
  EXPECT_LE(pooled, kFrames / 4);
  EXPECT_GE(measured, kFrames * 9 / 10);
  EXPECT_EQ(inside, measured);
}

// At 20 e- the same ball's orange barely shows in a disc (a few sigmas), while its darkness against
// the sky is plain: the disc's evidence is the two together (a chi-square of 2 dof), with the colour
// still required at matched_colour_z. Required alone at matched_z (5 sigma, the evidence before), it
// finds the ball in about half the frames (10 of 20, against 19 of 20).
TEST(MatchedSearch, FindsAFaintBallByItsColourAndItsDarknessTogether) {
  DimRig rig(20.0);
  DetectorOptions colour_only = rig.Options(true);
  colour_only.matched_colour_z = colour_only.matched_z;
  const BallDetector by_colour(rig.camera, colour_only);
  int measured = 0, inside = 0, colour = 0;
  constexpr int kFrames = 20;
  for (int i = 0; i < kFrames; ++i) {
    const Eigen::Isometry3d X = rig.Eye(i);
    const render::Frame f = rig.world.Render(rig.camera, X, rig.Ball(i), static_cast<std::uint64_t>(i));
    const FrameInfo info(X, 0.0, static_cast<std::uint64_t>(i));
    colour += by_colour.Detect(f.rgb.view(), info, std::nullopt).measurement.has_value();
    const Detection d = rig.with.Detect(f.rgb.view(), info, std::nullopt);
    if (!d.measurement) continue;
    ++measured;
    const testing::Score s = ScoreOf(*d.measurement, X.inverse() * rig.Ball(i));
    inside += s.direction_md <= 3.0 && s.depth_nd <= 3.0;
  }
  std::printf("colour alone %d, measured %d, inside %d\n", colour, measured, inside);
  EXPECT_GE(measured, kFrames * 9 / 10);
  EXPECT_LE(colour, measured - kFrames / 4);
  EXPECT_EQ(inside, measured);
}

TEST(MatchedSearch, TakesNothingForABallWhereThereIsNone) {
  DimRig rig;
  int found = 0;
  for (int i = 0; i < 40; ++i) {
    // Sky, walls, ground and the body's arms in view, the ball hidden.
    const Eigen::Isometry3d X = rig.world.Eye(DegToRad(-40.0 + 2.0 * i), DegToRad(i % 2 ? -25.0 : 5.0));
    render::Exposure e = rig.world.Still(X, rig.Ball(i));
    e.open.ball_visible = e.close.ball_visible = false;
    const render::Frame f = rig.world.Render(rig.camera, e, static_cast<std::uint64_t>(i));
    found += rig.with.Detect(f.rgb.view(), FrameInfo(X, 0.0, static_cast<std::uint64_t>(i)), std::nullopt)
                 .measurement.has_value();
  }
  std::printf("found %d\n", found);
  EXPECT_EQ(found, 0);
}

}  // namespace
}  // namespace eyecatch::perception
