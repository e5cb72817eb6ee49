// The smear tier (FrameRequest::smear_samples_per_pixel): the packets near the ball moving during
// the exposure get the tier's samples, with its own sampler, so a tier pixel is to the bit the pixel
// a full render at the tier's count makes, and every other pixel is the frame's without the tier.

#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/units.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::render {
namespace {

using testing::RenderFixture;

constexpr int kTier = 16;

FrameRequest Request(bool adaptive, int spp, int tier) {
  FrameRequest r;
  r.aovs = true;
  r.frame_index = 41;
  r.adaptive_sampling = adaptive;
  r.samples_per_pixel = spp;
  r.smear_samples_per_pixel = tier;
  return r;
}

// The ball flying 0.3 m across a 3 m view during the exposure, the eye still or turning.
Exposure Sweep(const RenderFixture& fx, bool turning) {
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  Exposure e = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  e.open.p_WBall = ball - Eigen::Vector3d(0.0, 0.3, 0.08);
  if (turning) e.X_WC_open = fx.EyeLookingAt(ball + Eigen::Vector3d(0.0, 0.25, 0.0));
  return e;
}

struct Cameras {
  FoveatedCamera foveated = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  PinholeCamera pinhole = PinholeCamera::FromFieldOfView(100, 60, DegToRad(50));
  FisheyeCamera fisheye = FisheyeCamera::FromFieldOfView(90, 90, DegToRad(200));
  std::array<const CameraModel*, 3> all() const { return {&foveated, &pinhole, &fisheye}; }
};

TEST(SmearTier, TierPixelsAreAFullRenderAtItsCountAndTheOthersAreUntouched) {
  RenderFixture fx;
  fx.scene.eye.light_level = 200.0;  // the sensor noise too is per pixel, after the mean
  Renderer renderer(fx.scene, fx.body);
  const Cameras cameras;
  for (const CameraModel* camera : cameras.all()) {
    for (const bool turning : {false, true}) {
      for (const bool adaptive : {false, true}) {
        const std::string name = ToString(camera->Describe().model) + (turning ? " turning" : " still") +
                                 (adaptive ? " adaptive" : " full");
        const Exposure e = Sweep(fx, turning);
        const Frame tier = renderer.Render(*camera, e, Request(adaptive, 4, kTier));
        const Frame off = renderer.Render(*camera, e, Request(adaptive, 4, 0));
        const Frame dense = renderer.Render(*camera, e, Request(false, kTier, 0));
        std::int64_t tier_pixels = 0, valid = 0, samples = 0, ball_pixels = 0, ball_in_tier = 0;
        for (int y = 0; y < camera->height(); ++y) {
          for (int x = 0; x < camera->width(); ++x) {
            const int n = tier.samples.at(x, y);
            valid += n > 0;
            samples += n;
            const bool ball = tier.ids.at(x, y) == static_cast<std::uint32_t>(ObjectId::kBall);
            ball_pixels += ball;
            ball_in_tier += ball && n == kTier;
            const Frame& same = n == kTier ? dense : off;
            tier_pixels += n == kTier;
            if (n != kTier) {
              ASSERT_EQ(n, off.samples.at(x, y)) << name;
            }
            for (int c = 0; c < 3; ++c) ASSERT_EQ(tier.rgb.at(x, y, c), same.rgb.at(x, y, c)) << name << " " << x << " " << y;
          }
        }
        EXPECT_GT(tier_pixels, 16) << name;
        EXPECT_LT(tier_pixels, valid / 4) << name;  // the ball's neighbourhood, not the frame
        EXPECT_EQ(ball_in_tier, ball_pixels) << name;  // the ball at shutter close is inside the tier
        // Full sampling's count with the tier's in its packets; an adaptive still eye also traced the
        // tier's pixels once in its first pass (a turning eye samples every pixel fully).
        EXPECT_EQ(tier.full_primary_rays, 4 * (valid - tier_pixels) + kTier * tier_pixels) << name;
        EXPECT_EQ(tier.primary_rays, adaptive && !turning ? samples + tier_pixels : tier.full_primary_rays) << name;
        EXPECT_TRUE(tier.ids == off.ids && tier.depth == off.depth) << name;
      }
    }
  }
}

TEST(SmearTier, AStillBallOrAnOffTierChangesNothing) {
  RenderFixture fx;
  Renderer renderer(fx.scene, fx.body);
  const Cameras cameras;
  Exposure still = Sweep(fx, true);
  still.open.p_WBall = still.close.p_WBall;  // the eye turns, the ball stays
  for (const bool adaptive : {false, true}) {
    const Frame tier = renderer.Render(cameras.foveated, still, Request(adaptive, 4, kTier));
    const Frame off = renderer.Render(cameras.foveated, still, Request(adaptive, 4, 0));
    EXPECT_TRUE(tier.rgb == off.rgb && tier.samples == off.samples);
    EXPECT_EQ(tier.primary_rays, off.primary_rays);
    // At or below samples_per_pixel the tier is no tier.
    const Frame low = renderer.Render(cameras.foveated, Sweep(fx, false), Request(adaptive, 4, 4));
    const Frame none = renderer.Render(cameras.foveated, Sweep(fx, false), Request(adaptive, 4, 0));
    EXPECT_TRUE(low.rgb == none.rgb && low.samples == none.samples);
  }
}

// A ball across the image's border, its centre outside all exposure long (it flies along the line of
// sight): the tier still covers the part the eye sees (render/internal/smear_footprint.h).
TEST(SmearTier, ABallAcrossTheBorderGetsTheTierWhereItIsSeen) {
  RenderFixture fx;
  Renderer renderer(fx.scene, fx.body);
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(100, 60, DegToRad(50));
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const Eigen::Vector3d away = (ball - fx.EyePosition()).normalized();
  Exposure e = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  // Turned so that the centre is 0.4 of the ball's angular radius beyond the right edge (25 deg).
  const double alpha = std::asin(fx.scene.ball.radius_m / (ball - fx.EyePosition()).norm());
  const Eigen::Matrix3d turn(Eigen::AngleAxisd(DegToRad(25.0) + 0.4 * alpha, Eigen::Vector3d::UnitZ()));
  e.X_WC_open.linear() = e.X_WC_close.linear() = e.X_WC_close.linear() * turn;
  e.open.p_WBall = ball + 0.3 * away;
  const Frame tier = renderer.Render(camera, e, Request(true, 4, kTier));
  int ball_pixels = 0, in_tier = 0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const bool seen = tier.ids.at(x, y) == static_cast<std::uint32_t>(ObjectId::kBall);
      ball_pixels += seen;
      in_tier += seen && tier.samples.at(x, y) == kTier;
    }
  }
  EXPECT_GT(ball_pixels, 0);
  EXPECT_EQ(in_tier, ball_pixels);
}

TEST(SmearTier, SameBytesWithOneOrTwoThreads) {
  RenderFixture fx;
  fx.scene.eye.light_level = 200.0;
  Renderer renderer(fx.scene, fx.body);
  const Cameras cameras;
  for (const CameraModel* camera : cameras.all()) {
    for (const bool turning : {false, true}) {
      Frame one, two;
      {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = renderer.Render(*camera, Sweep(fx, turning), Request(true, 4, kTier));
      }
      {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = renderer.Render(*camera, Sweep(fx, turning), Request(true, 4, kTier));
      }
      EXPECT_TRUE(one.rgb == two.rgb && one.samples == two.samples) << ToString(camera->Describe().model);
      EXPECT_EQ(one.primary_rays, two.primary_rays);
    }
  }
}

}  // namespace
}  // namespace eyecatch::render
