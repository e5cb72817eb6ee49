// The detector on motion-blurred rendered images: a saccade's smear named and its measurement honest,
// a moving ball measured at mid-exposure within its sigmas.

#include "perception/ball_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/median.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "tests/perception/measurement_score.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

using testing::OptionsFor;
using testing::Score;
using testing::ScoreOf;
using testing::TestWorld;

TEST(BallDetector, ASaccadeSmearIsNamedAndItsMeasurementHonest) {
  // The eye sweeps during a 10 ms exposure (the renderer interpolates the camera), the ball still at
  // 3 m. With the efference copy of the sweep the measurement is made at mid-exposure: its truth is
  // the ball in the eye frame of that instant, which the measurement carries.
  TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(world.scene));
  const Eigen::Vector3d eye = world.EyePosition();
  const Eigen::Vector3d ball = eye + 3.0 * DirectionFromAzEl(0.05, 0.1);
  const double diameter_deg = RadToDeg(2 * std::asin(world.scene.ball.radius_m / 3.0));
  int named = 0;
  const struct {
    double sweep_deg, ecc_deg;
  } cases[] = {{0.3, 0.0}, {0.3, 8.0}, {0.6, 0.0}, {1.0, 0.0}, {1.0, 8.0}, {1.5, 0.0}, {1.5, 8.0}, {4.0, 0.0}};
  for (const auto& c : cases) {
    {
      const double sweep_deg = c.sweep_deg, ecc_deg = c.ecc_deg;
      const Eigen::Vector2d ae = AzElFromDirection(ball - eye);
      const Eigen::Isometry3d X_close = world.Eye(ae.x() + DegToRad(ecc_deg), ae.y());
      const Eigen::Isometry3d X_open = world.Eye(ae.x() + DegToRad(ecc_deg + sweep_deg), ae.y() + DegToRad(0.3 * sweep_deg));
      render::Exposure e = world.Still(X_close, ball);
      e.X_WC_open = X_open;
      const auto frame = world.Render(camera, e, 0, 16);
      const Detection d = detector.Detect(frame.rgb.view(), {X_close, 1.0, 0, 0.01, X_open}, std::nullopt);
      const bool streak = sweep_deg > DetectorOptions{}.smear_above * diameter_deg;
      if (streak) {
        named += d.reason == Reason::kSmeared || (!d.measurement && d.reason == Reason::kNoBlob);
        EXPECT_TRUE(d.reason == Reason::kSmeared || d.reason == Reason::kNoBlob) << sweep_deg << " " << ReasonName(d.reason);
      }
      if (!d.measurement) {
        EXPECT_TRUE(streak) << sweep_deg;
        continue;
      }
      EXPECT_DOUBLE_EQ(d.measurement->t_s, 1.0 - 0.005);  // mid-exposure
      const Score sc = ScoreOf(*d.measurement, d.measurement->X_WE.inverse() * ball);
      EXPECT_LT(sc.direction_md, 3.0) << sweep_deg << " " << ecc_deg;
      EXPECT_LT(sc.depth_nd, 3.0) << sweep_deg << " " << ecc_deg;
    }
  }
  EXPECT_GE(named, 4);  // 1.0 and 1.5 degrees (the ball is 1.3 across) at two eccentricities, and 4
}

TEST(BallDetector, AMotionBlurredBallIsMeasuredHonestlyAtMidExposure) {
  // The default eye (256 x 256 over 90 degrees) and a 5 or 10 ms exposure ending at the frame: the
  // ball moves at 1-10 m/s in any direction (a throw) and, in half the frames, the eye turns at up to
  // 100 degrees per second about any axis (pursuit, a slow saccade) while the shutter is open. The
  // renderer sweeps both over the exposure. With the exposure and the eye's pose at shutter open, the
  // measurement is the ball at mid-exposure in the eye frame of that instant, and it must lie within
  // 3 sigma of it, in direction and in range, in >= 97% of the frames measured (seed 777; the
  // constants were set on seed 778). A streak too faint or long to pass as the ball is refused.
  TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(world.scene));
  const double R = world.scene.ball.radius_m;
  for (const double exposure : {0.005, 0.01}) {
    int frames = 0, measured = 0, dir_in = 0, depth_in = 0, smeared = 0;
    double dir_sq = 0, depth_sq = 0, smear_max = 0;
    std::vector<double> angle_err, depth_err;
    for (int i = 0; frames < 80 && i < 400; ++i) {
      RandomStream rng(777, StreamPurpose::kTest, {static_cast<std::uint64_t>(i)});
      const double az = rng.Uniform(DegToRad(-40), DegToRad(40)), el = rng.Uniform(DegToRad(-30), DegToRad(20));
      const Eigen::Isometry3d X_close = world.Eye(az, el);
      const double ecc = rng.Uniform(0.0, DegToRad(30)), psi = rng.Uniform(0.0, 2 * kPi);
      const double depth = std::exp(rng.Uniform(std::log(0.7), std::log(8.0)));
      const Eigen::Vector3d d_E(std::cos(ecc), std::sin(ecc) * std::cos(psi), std::sin(ecc) * std::sin(psi));
      const Eigen::Vector3d p_close = X_close * (depth * d_E);
      const Eigen::Vector3d v = rng.Uniform(1.0, 10.0) * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
      const Eigen::Vector3d p_open = p_close - v * exposure;
      Eigen::Isometry3d X_open = X_close;
      if (i % 2 == 1) {
        const Eigen::Vector3d w = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
        X_open.linear() = Eigen::AngleAxisd(-rng.Uniform(0.0, DegToRad(100)) * exposure, w).toRotationMatrix() * X_close.linear();
      }
      bool in_room = true;
      for (const Eigen::Vector3d& p : {p_open, p_close}) {
        in_room = in_room && p.z() > R + 0.02 && p.x() < 8 - R - 0.02 && std::abs(p.y()) < 4 - R - 0.02;
      }
      if (!in_room) continue;
      render::Exposure e = world.Still(X_close, p_close);
      e.X_WC_open = X_open;
      e.open.p_WBall = p_open;
      const auto frame = world.Render(camera, e, 5000 + i);
      // The ball wholly in view at both ends of the exposure, nothing in front of it at close.
      const Eigen::Vector3d p_E_close = X_close.inverse() * p_close;
      if (testing::VisibleFraction(camera, frame, p_E_close, R) < 1.0) continue;
      bool cut = false;
      for (const Eigen::Vector3d& p_E : {p_E_close, Eigen::Vector3d(X_open.inverse() * p_open)}) {
        Eigen::Vector3d t1 = p_E.unitOrthogonal(), t2 = p_E.normalized().cross(t1);
        const double r = 1.3 * std::asin(R / p_E.norm()) + DegToRad(1);
        for (int k = 0; k < 16 && !cut; ++k) {
          const double a = 2 * kPi * k / 16;
          cut = !camera.RayToPixel(std::cos(r) * p_E.normalized() + std::sin(r) * (std::cos(a) * t1 + std::sin(a) * t2));
        }
      }
      if (cut) continue;
      ++frames;
      const Detection d = detector.Detect(frame.rgb.view(), {X_close, 1.0, static_cast<std::uint64_t>(i), exposure, X_open},
                                          std::nullopt);
      if (!d.measurement) {
        // No measurement only for a streak too faint or too long to be seen as the ball.
        EXPECT_NE(d.reason, Reason::kNone) << i;
        continue;
      }
      ++measured;
      smeared += d.reason == Reason::kSmeared;
      smear_max = std::max(smear_max, d.smear);
      EXPECT_DOUBLE_EQ(d.measurement->t_s, 1.0 - 0.5 * exposure);
      const Eigen::Vector3d p_mid = 0.5 * (p_open + p_close);
      const Score sc = ScoreOf(*d.measurement, d.measurement->X_WE.inverse() * p_mid);
      dir_in += sc.direction_md <= 3.0;
      depth_in += sc.depth_nd <= 3.0;
      dir_sq += sc.normalised.squaredNorm() / 2;
      depth_sq += sc.depth_norm * sc.depth_norm;
      angle_err.push_back(sc.angle_rad);
      depth_err.push_back(std::abs(d.measurement->z[2] / (d.measurement->X_WE.inverse() * p_mid).norm() - 1.0));
      if (sc.direction_md > 3.0 || sc.depth_nd > 3.0) {
        std::printf("outside 3 sigma: #%d %s, streak %.2f diameters, depth %.2f m: direction %.2f, depth %.2f\n", i,
                    ReasonName(d.reason), d.smear, depth, sc.direction_md, sc.depth_nd);
      }
    }
    const double dir_frac = double(dir_in) / measured, depth_frac = double(depth_in) / measured;
    std::printf("exposure %.0f ms: measured %d of %d (%d smeared, longest streak %.2f diameters); inside 3 sigma: "
                "direction %.3f, depth %.3f; rms normalised error: direction %.2f, depth %.2f\n",
                1e3 * exposure, measured, frames, smeared, smear_max, dir_frac, depth_frac,
                std::sqrt(dir_sq / measured), std::sqrt(depth_sq / measured));
    std::printf("  median errors: direction %.2f arcmin, depth %.2f%%\n", RadToDeg(Median(angle_err)) * 60,
                100 * Median(depth_err));
    EXPECT_GE(frames, 60);
    EXPECT_GE(measured, 0.8 * frames);
    EXPECT_GE(dir_frac, 0.97) << exposure;
    EXPECT_GE(depth_frac, 0.97) << exposure;
  }
}

}  // namespace
}  // namespace eyecatch::perception
