// Adaptive sampling and regions of the eye renderer (render/internal/adaptive_sampling.h,
// FrameRequest::region): refined pixels are full sampling's to the bit, flat regions get one sample,
// edges the full count, the default threshold keeps full sampling's image error, any thread count
// gives the same bytes; a region traces only the tiles it meets.

#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/units.h"
#include "render/eye_camera.h"
#include "render/image_compare.h"
#include "scenes/ball_flight.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::render {
namespace {

using testing::RenderFixture;

// Adaptive sampling (render/internal/adaptive_sampling.h): one sample where the first pass shows no
// edge, full sampling's samples elsewhere.
FrameRequest AdaptiveRequest(bool adaptive) {
  FrameRequest r;
  r.aovs = true;
  r.frame_index = 23;
  r.adaptive_sampling = adaptive;
  return r;
}

// A still eye, the ball moving across the exposure: the case adaptive sampling refines by what moves.
Exposure BallSweep(const RenderFixture& fx, const Eigen::Vector3d& ball) {
  Exposure e = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  e.open.p_WBall = ball - Eigen::Vector3d(0.0, 0.15, 0.05);
  return e;
}

TEST(AdaptiveSampling, RefinedPixelsAreFullSamplingsToTheBitAndTheRaysAreCounted) {
  RenderFixture fx;
  fx.scene.eye.light_level = 200.0;  // the sensor noise too is applied once per pixel, after the mean
  Renderer renderer(fx.scene, fx.body);
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const auto foveated = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const auto pinhole = PinholeCamera::FromFieldOfView(100, 60, DegToRad(50));
  const auto fisheye = FisheyeCamera::FromFieldOfView(90, 90, DegToRad(200));
  const Exposure still = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  for (const CameraModel* camera : std::initializer_list<const CameraModel*>{&foveated, &pinhole, &fisheye}) {
    for (const Exposure& e : {still, BallSweep(fx, ball)}) {
      const Frame full = renderer.Render(*camera, e, AdaptiveRequest(false));
      const Frame adaptive = renderer.Render(*camera, e, AdaptiveRequest(true));
      std::int64_t refined = 0, single = 0, samples = 0, valid = 0;
      for (int y = 0; y < camera->height(); ++y) {
        for (int x = 0; x < camera->width(); ++x) {
          const int n = adaptive.samples.at(x, y);
          ASSERT_TRUE(n == 0 || n == 1 || n == 4) << n;
          ASSERT_EQ(n == 0, full.samples.at(x, y) == 0);
          valid += n > 0;
          samples += n;
          single += n == 1;
          if (n != 4) continue;
          ++refined;
          for (int c = 0; c < 3; ++c) ASSERT_EQ(adaptive.rgb.at(x, y, c), full.rgb.at(x, y, c)) << x << " " << y;
        }
      }
      const std::string name = ToString(camera->Describe().model);
      EXPECT_GT(refined, 0) << name;
      EXPECT_GT(single, valid / 4) << name;  // most of the frame is wall, ground and sky
      EXPECT_EQ(adaptive.primary_rays, samples);
      EXPECT_EQ(adaptive.full_primary_rays, 4 * valid);
      EXPECT_EQ(full.primary_rays, full.full_primary_rays);
      EXPECT_EQ(full.full_primary_rays, 4 * valid);
      EXPECT_LE(adaptive.shadow_rays, full.shadow_rays) << name;
      EXPECT_TRUE(adaptive.ids == full.ids && adaptive.depth == full.depth);
    }
  }
  // An eye turning during the exposure moves every pixel: all are sampled fully.
  Exposure turning = still;
  turning.X_WC_open = fx.EyeLookingAt(ball + Eigen::Vector3d(0, 0.2, 0));
  const Frame full = renderer.Render(foveated, turning, AdaptiveRequest(false));
  const Frame adaptive = renderer.Render(foveated, turning, AdaptiveRequest(true));
  EXPECT_TRUE(adaptive.rgb == full.rgb);
  EXPECT_EQ(adaptive.primary_rays, full.primary_rays);
}

// A region (FrameRequest::region): only the tiles meeting it are traced, each pixel there as in the
// whole frame (full sampling; with adaptive sampling every refined pixel is still full sampling's),
// and the rest is black, depth +inf, id 0, with the rays counted for the traced tiles only.
TEST(Renderer, ARegionTracesOnlyTheTilesItMeets) {
  RenderFixture fx;
  Renderer renderer(fx.scene, fx.body);
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const auto camera = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const Exposure still = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  const PixelRect rect{40, 50, 30, 20};  // meets tile columns 2-4 and rows 3-4
  for (bool adaptive : {false, true}) {
    const Frame whole = renderer.Render(camera, still, AdaptiveRequest(false));
    FrameRequest r = AdaptiveRequest(adaptive);
    r.region = rect;
    const Frame part = renderer.Render(camera, still, r);
    std::int64_t traced = 0;
    for (int y = 0; y < camera.height(); ++y) {
      for (int x = 0; x < camera.width(); ++x) {
        const bool inside = x >= 32 && x < 80 && y >= 48 && y < 80;
        traced += inside;
        if (!inside) {
          ASSERT_EQ(part.rgb.at(x, y, 0) + part.rgb.at(x, y, 1) + part.rgb.at(x, y, 2), 0) << x << " " << y;
          ASSERT_EQ(part.ids.at(x, y), 0u);
          ASSERT_TRUE(std::isinf(part.depth.at(x, y)));
          continue;
        }
        ASSERT_EQ(part.ids.at(x, y), whole.ids.at(x, y));
        if (part.samples.at(x, y) != 4) continue;
        for (int c = 0; c < 3; ++c) ASSERT_EQ(part.rgb.at(x, y, c), whole.rgb.at(x, y, c)) << x << " " << y;
      }
    }
    EXPECT_EQ(part.full_primary_rays, 4 * traced) << adaptive;
    if (adaptive) {
      EXPECT_LT(part.primary_rays, 4 * traced);  // sky and wall there: one sample
    } else {
      EXPECT_EQ(part.primary_rays, 4 * traced);
    }
    // Nothing of the frame before is left in a region's: after a whole frame with a ball moving over
    // the exposure (edges everywhere it swept), the same region on a fresh renderer gives the same bytes.
    const Eigen::Isometry3d X_WE = still.X_WC_close;
    auto at_pixel = [&](double u, double v) { return X_WE * (0.6 * camera.PixelToRay({u, v})); };
    Exposure sweep = Exposure::Still(X_WE, {at_pixel(30, 64), true, fx.pose.X_WL});
    sweep.open.p_WBall = at_pixel(18, 64);  // just left of the traced tiles (x from 32)
    renderer.Render(camera, sweep, AdaptiveRequest(true));
    const Frame again = renderer.Render(camera, still, r);
    Renderer fresh(fx.scene, fx.body);
    const Frame first = fresh.Render(camera, still, r);
    EXPECT_TRUE(again.rgb == first.rgb && again.samples == first.samples) << adaptive;
  }
}

TEST(AdaptiveSampling, AFlatRegionGetsOneSample) {
  RenderFixture fx;
  // Straight up into the sky (no wall reaches 40 degrees of elevation): a smooth gradient, no edge.
  const auto camera = PinholeCamera::FromFieldOfView(64, 64, DegToRad(60));
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(fx.EyePosition() + DirectionFromAzEl(0.0, DegToRad(80)));
  const Exposure e = Exposure::Still(X_WE, {Eigen::Vector3d(3.0, 0.0, 1.0), true, fx.pose.X_WL});
  const Frame f = fx.renderer.Render(camera, e, AdaptiveRequest(true));
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) ASSERT_EQ(f.samples.at(x, y), 1) << x << " " << y;
  }
  EXPECT_EQ(f.primary_rays, 64 * 64);
  EXPECT_EQ(f.full_primary_rays, 4 * 64 * 64);
  EXPECT_EQ(f.shadow_rays, 0);  // the sky casts none
}

TEST(AdaptiveSampling, AnObjectEdgeGetsTheFullCount) {
  RenderFixture fx;
  // The ball against the sky, 20 pixels across: every pixel on its outline (by the centre-ray ids) gets
  // all samples; pixels well away from it keep one.
  const auto camera = PinholeCamera::FromFieldOfView(96, 96, DegToRad(20));
  const Eigen::Vector3d eye = fx.EyePosition(), axis = DirectionFromAzEl(0.2, DegToRad(40));
  const Eigen::Vector3d ball = eye + 1.0 * axis;
  const Exposure e = Exposure::Still(fx.EyeLookingAt(eye + axis), {ball, true, fx.pose.X_WL});
  const Frame f = fx.renderer.Render(camera, e, AdaptiveRequest(true));
  const auto is_ball = [&](int x, int y) { return f.ids.at(x, y) == static_cast<std::uint32_t>(ObjectId::kBall); };
  int outline = 0, far = 0;
  const Eigen::Vector2d centre = *camera.RayToPixel(e.X_WC_close.inverse() * ball);
  for (int y = 1; y + 1 < 96; ++y) {
    for (int x = 1; x + 1 < 96; ++x) {
      const bool edge = is_ball(x, y) != is_ball(x + 1, y) || is_ball(x, y) != is_ball(x, y + 1) ||
                        is_ball(x, y) != is_ball(x - 1, y) || is_ball(x, y) != is_ball(x, y - 1);
      if (edge) {
        ++outline;
        EXPECT_EQ(f.samples.at(x, y), 4) << x << " " << y;
      }
      if ((Eigen::Vector2d(x, y) - centre).norm() > 25.0) {
        ++far;
        EXPECT_EQ(f.samples.at(x, y), 1) << x << " " << y;
      }
    }
  }
  EXPECT_GT(outline, 40);
  EXPECT_GT(far, 4000);
}

// What the default threshold (eye.adaptive_threshold) is for: against a 64-sample reference, the
// default eye frame (256 x 256 foveated, 4 spp) looking at the thrower (wall and ground behind, the most
// texture) has the RMS error of full sampling within 2 %, with far fewer primary rays; one sample per
// pixel everywhere has more than twice the error.
TEST(AdaptiveSampling, TheDefaultThresholdKeepsFullSamplingsImageError) {
  RenderFixture fx;
  const auto camera = MakeEyeCamera(fx.scene.eye);
  const Eigen::Vector3d ball = scenes::BallFlight(fx.scene.ball, fx.scene.duration_s).PositionAt(0.05);
  const Exposure e = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  const auto rms = [](const ImageRgb8& a, const ImageRgb8& b) {
    double sum = 0;
    for (int y = 0; y < a.height(); ++y) {
      for (int x = 0; x < a.width(); ++x) {
        for (int c = 0; c < 3; ++c) sum += std::pow(a.at(x, y, c) - b.at(x, y, c), 2);
      }
    }
    return std::sqrt(sum / (3.0 * a.width() * a.height()));
  };
  FrameRequest r;
  r.samples_per_pixel = 64;
  const Frame reference = fx.renderer.Render(*camera, e, r);
  r.samples_per_pixel = 1;
  const double one = rms(fx.renderer.Render(*camera, e, r).rgb, reference.rgb);
  r.samples_per_pixel = fx.scene.eye.samples_per_pixel;
  const double full = rms(fx.renderer.Render(*camera, e, r).rgb, reference.rgb);
  r.adaptive_sampling = fx.scene.eye.adaptive_sampling;
  r.adaptive_threshold = static_cast<float>(fx.scene.eye.adaptive_threshold);
  ASSERT_TRUE(r.adaptive_sampling);
  const Frame adaptive = fx.renderer.Render(*camera, e, r);
  EXPECT_LT(rms(adaptive.rgb, reference.rgb), 1.02 * full) << full;
  EXPECT_GT(one, 2.0 * full);
  EXPECT_LT(adaptive.primary_rays, 0.8 * adaptive.full_primary_rays);
}

// With adaptive sampling the decision is made over the whole first pass: the same bytes with one
// thread or two, for every camera model, the ball moving over the exposure.
TEST(AdaptiveSampling, SameBytesWithOneOrTwoThreads) {
  RenderFixture fx;
  fx.scene.eye.light_level = 200.0;
  Renderer renderer(fx.scene, fx.body);
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const Exposure e = BallSweep(fx, ball);
  const auto foveated = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const auto pinhole = PinholeCamera::FromFieldOfView(100, 60, DegToRad(50));
  const auto fisheye = FisheyeCamera::FromFieldOfView(90, 90, DegToRad(200));
  for (const CameraModel* camera : std::initializer_list<const CameraModel*>{&foveated, &pinhole, &fisheye}) {
    Frame one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = renderer.Render(*camera, e, AdaptiveRequest(true));
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = renderer.Render(*camera, e, AdaptiveRequest(true));
    }
    EXPECT_TRUE(one.rgb == two.rgb) << ToString(camera->Describe().model);
    EXPECT_TRUE(one.samples == two.samples);
    EXPECT_EQ(one.primary_rays, two.primary_rays);
    EXPECT_EQ(one.shadow_rays, two.shadow_rays);
  }
}

}  // namespace
}  // namespace eyecatch::render
