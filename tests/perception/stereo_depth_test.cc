// Depth from two eyes (perception/stereo_depth.h): the triangulated range against the exact geometry,
// its sigma against the closed form r^2 sigma_disparity / b, the acuity's draw against that sigma over
// a seeded set, the failures (parallel, behind, two different things), the fusion's closed form; and
// rendered pairs of a 20/20 retina at 1-3 m, whose depth error is what stereo acuity predicts.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "perception/stereo_depth.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

constexpr double kBaseline = 0.063;
constexpr double kArcsec = kArcminToRad / 60.0;

// The exact measurement of the point p_W from an eye, with direction sigma `sigma` on each axis.
BallMeasurement Exact(const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_W, double sigma, double range_sigma = 0.1) {
  BallMeasurement m;
  m.X_WE = X_WE;
  m.z = EyeSphericalFromPoint<double>(Eigen::Vector3d(X_WE.inverse() * p_W));
  m.R = Eigen::Vector3d(std::pow(sigma / std::cos(m.z[1]), 2), sigma * sigma, range_sigma * range_sigma).asDiagonal();
  return m;
}

struct Pair {
  Eigen::Vector3d left{0.0, 0.5 * kBaseline, 1.6}, right{0.0, -0.5 * kBaseline, 1.6};
};

TEST(StereoDepth, ExactDirectionsGiveTheExactRange) {
  const Pair eyes;
  StereoOptions o;
  for (int i = 0; i < 200; ++i) {
    RandomStream rng(1, StreamPurpose::kTest, {static_cast<std::uint64_t>(i)});
    const double r = std::exp(rng.Uniform(std::log(0.3), std::log(8.0)));
    const Eigen::Vector3d p = eyes.right + r * DirectionFromAzEl(rng.Uniform(-0.7, 0.7), rng.Uniform(-0.5, 0.5));
    // Each eye looks near the ball, not at it: the directions are in eye frames of their own.
    const BallMeasurement a = Exact(PoseLookingAt(eyes.right, p + Eigen::Vector3d(0, 0.05, 0.02)), p, 1e-4);
    const BallMeasurement b = Exact(PoseLookingAt(eyes.left, p - Eigen::Vector3d(0, 0.03, 0.04)), p, 1e-4);
    const StereoResult s = TriangulateRange(a, b, o, i);
    ASSERT_TRUE(s.range) << i;
    EXPECT_NEAR(s.range->range_m, r, 1e-9 * r) << i;
    EXPECT_LT(s.range->vertical_sigmas, 1e-3);
  }
}

TEST(StereoDepth, SigmaIsTheClosedForm) {
  const Pair eyes;
  const double sigma = 20 * kArcsec, acuity = 30 * kArcsec;
  StereoOptions o;
  o.acuity_rad = acuity;
  for (double r : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    // Straight ahead of the eyes' midpoint: the baseline across both lines of sight.
    const Eigen::Vector3d p(r, 0.0, 1.6);
    const StereoResult s = TriangulateRange(Exact(PoseLookingAt(eyes.right, p), p, sigma), Exact(PoseLookingAt(eyes.left, p), p, sigma), o, 0);
    ASSERT_TRUE(s.range);
    // dr/dth = r^2 / b exactly for the symmetric pair, up to the (b / 2r)^2 of the half-angle.
    const double expected = r * r / kBaseline * std::sqrt(2 * sigma * sigma + acuity * acuity);
    EXPECT_NEAR(s.range->sigma_m, expected, 0.01 * expected) << r;
  }
}

TEST(StereoDepth, TheAcuityDrawIsUnbiasedAndAsLargeAsItsSigma) {
  const Pair eyes;
  StereoOptions o;
  o.acuity_rad = 30 * kArcsec;
  o.seed = 7;
  for (double r : {1.0, 2.0, 3.0}) {
    const Eigen::Vector3d p(r, 0.3, 1.2);
    const BallMeasurement a = Exact(PoseLookingAt(eyes.right, p), p, 1e-9), b = Exact(PoseLookingAt(eyes.left, p), p, 1e-9);
    const int n = 4000;
    double sum = 0, sq = 0, stated = 0;
    for (int k = 0; k < n; ++k) {
      const StereoResult s = TriangulateRange(a, b, o, k);
      ASSERT_TRUE(s.range);
      const double e = s.range->range_m - (p - eyes.right).norm();
      sum += e, sq += e * e, stated += s.range->sigma_m;
    }
    const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean), sigma = stated / n;
    // The closed form (law of sines in the triangle of the eyes and the ball): the range along the
    // dominant line moves s^2 / (b sin alpha) per radian of the other line, s that eye's distance to
    // the ball and b sin alpha the baseline across the dominant line.
    const Eigen::Vector3d d = (p - eyes.right).normalized();
    const double across = (eyes.left - eyes.right).cross(d).norm();
    EXPECT_NEAR(sigma, (p - eyes.left).squaredNorm() * o.acuity_rad / across, 1e-3 * sigma) << r;
    EXPECT_NEAR(sd, sigma, 0.05 * sigma) << r;  // 4000 draws: the sd's own error is about 1.1%
    EXPECT_LT(std::abs(mean), 4 * sigma / std::sqrt(n) + 1e-3 * sigma) << r;  // bias: r^2 curvature is second order
  }
}

TEST(StereoDepth, NoRangeWhereDisparityTellsNothingOrTwoThingsWereSeen) {
  const Pair eyes;
  StereoOptions o;
  const double sigma = kArcminToRad;
  // Far: 63 mm at 2 km is 6.5 arcsec of disparity, far below one arcminute's sigma.
  const Eigen::Vector3d far(2000.0, 0.0, 1.6);
  StereoResult s = TriangulateRange(Exact(PoseLookingAt(eyes.right, far), far, sigma), Exact(PoseLookingAt(eyes.left, far), far, sigma), o, 0);
  EXPECT_FALSE(s.range);
  EXPECT_EQ(s.failure, StereoFailure::kParallel);
  // No baseline.
  const Eigen::Vector3d p(2.0, 0.0, 1.6);
  s = TriangulateRange(Exact(PoseLookingAt(eyes.right, p), p, sigma), Exact(PoseLookingAt(eyes.right, p), p, sigma), o, 0);
  EXPECT_EQ(s.failure, StereoFailure::kParallel);
  // The other eye saw something 1 degree higher: its line passes 3.5 cm from the dominant one's at 2 m.
  const Eigen::Vector3d above = eyes.left + RotationFromAzEl(0, DegToRad(1.0)) * (p - eyes.left);
  s = TriangulateRange(Exact(PoseLookingAt(eyes.right, p), p, sigma), Exact(PoseLookingAt(eyes.left, p), above, sigma), o, 0);
  EXPECT_FALSE(s.range);
  EXPECT_EQ(s.failure, StereoFailure::kMismatch);
  // Lines that diverge (crossed the wrong way) meet behind the eyes.
  const Eigen::Vector3d left_of = eyes.left + Eigen::Vector3d(2.0, 0.2, 0.0), right_of = eyes.right + Eigen::Vector3d(2.0, -0.2, 0.0);
  s = TriangulateRange(Exact(PoseLookingAt(eyes.right, right_of), right_of, sigma), Exact(PoseLookingAt(eyes.left, left_of), left_of, sigma), o, 0);
  EXPECT_FALSE(s.range);
  EXPECT_EQ(s.failure, StereoFailure::kBehind);
}

TEST(StereoDepth, FusionIsInverseVarianceWeighted) {
  BallMeasurement m;
  m.z = Eigen::Vector3d(0.1, -0.2, 2.2);
  m.R << 1e-6, 0, 2e-5, 0, 2e-6, 1e-5, 2e-5, 1e-5, 0.01;  // range sigma 10 cm
  StereoRange s;
  s.range_m = 2.0;
  s.sigma_m = 0.05;
  const BallMeasurement f = FuseRange(m, s);
  const double w = 0.0025 / (0.01 + 0.0025);  // the size cue's share
  EXPECT_NEAR(f.z[2], w * 2.2 + (1 - w) * 2.0, 1e-12);
  EXPECT_NEAR(f.R(2, 2), 0.01 * 0.0025 / 0.0125, 1e-15);
  EXPECT_NEAR(f.R(0, 2), w * 2e-5, 1e-18);
  EXPECT_NEAR(f.R(2, 1), w * 1e-5, 1e-18);
  EXPECT_EQ(f.z.head<2>(), m.z.head<2>());
  EXPECT_TRUE((f.R.topLeftCorner<2, 2>().array() == m.R.topLeftCorner<2, 2>().array()).all());
  EXPECT_EQ(f.R.llt().info(), Eigen::Success);
}

// Rendered pairs: a 20/20 retina (1 arcmin central pixels), both eyes of a character fixating near a
// ball at 1-3 m, a person's stereo acuity (30 arcsec). The range error follows the stated sigma
// (inside 3 sigma, its RMS about one sigma), that sigma is what the acuity predicts plus the images'
// own disparity noise (at most 1.5 times s^2 acuity / (b sin alpha), about r^2 acuity / b), and it is
// several times smaller than a person's error of depth from size (a 5% Weber fraction).
TEST(StereoDepth, RenderedEyesMeasureDepthAsStereoAcuityPredicts) {
  testing::TestWorld world;
  const FoveatedCamera camera(256, 256, kArcminToRad, DegToRad(2.5));
  DetectorOptions d;
  d.ball_color = world.scene.ball.color;
  d.ball_radius_m = world.scene.ball.radius_m;
  d.noise_model = NoiseModel::kNeural;  // a person: the range from size 5% of the range (Weber)
  const BallDetector detector(camera, d);
  StereoOptions o;
  o.acuity_rad = 30 * kArcsec;
  const Eigen::Vector3d mid = world.EyePosition();
  const Eigen::Vector3d right = mid - Eigen::Vector3d(0, 0.5 * kBaseline, 0), left = mid + Eigen::Vector3d(0, 0.5 * kBaseline, 0);
  const int n = 24;
  int inside = 0, fused = 0;
  double sq_norm = 0, sq_pred = 0, sq_size = 0, sq_stereo = 0;
  for (int i = 0; i < n; ++i) {
    RandomStream rng(3, StreamPurpose::kTest, {static_cast<std::uint64_t>(i)});
    const double r = rng.Uniform(1.0, 3.0);
    const Eigen::Vector3d p = mid + r * DirectionFromAzEl(rng.Uniform(-0.35, 0.35), rng.Uniform(-0.3, 0.1));
    // Fixation a little off the ball in each eye (vergence is never exact).
    auto off = [&] {
      const double y = rng.Uniform(-1, 1), z = rng.Uniform(-1, 1);  // in this order
      return Eigen::Vector3d(0.0, 0.004 * r * y, 0.004 * r * z);
    };
    const Eigen::Isometry3d X_R = PoseLookingAt(right, p + off()), X_L = PoseLookingAt(left, p + off());
    const Detection a = detector.Detect(world.Render(camera, X_R, p, 2 * i).rgb.view(), FrameInfo(X_R, 0, 2 * i), std::nullopt);
    const Detection b = detector.Detect(world.Render(camera, X_L, p, 2 * i + 1).rgb.view(), FrameInfo(X_L, 0, 2 * i + 1), std::nullopt);
    ASSERT_TRUE(a.image_measurement && b.image_measurement) << i;
    const StereoResult s = TriangulateRange(*a.image_measurement, *b.image_measurement, o, i);
    ASSERT_TRUE(s.range) << i;
    ++fused;
    const double truth = (p - right).norm();
    const double e = s.range->range_m - truth;
    const double across = (left - right).cross((p - right).normalized()).norm();
    const double predicted = (p - left).squaredNorm() * o.acuity_rad / across;
    inside += std::abs(e) <= 3 * s.range->sigma_m;
    sq_norm += std::pow(e / s.range->sigma_m, 2);
    sq_pred += std::pow(s.range->sigma_m / predicted, 2);
    sq_stereo += e * e;
    sq_size += std::pow(a.measurement->z[2] - truth, 2);
  }
  const double rms_norm = std::sqrt(sq_norm / fused), rms_pred = std::sqrt(sq_pred / fused);
  std::printf("stereo, 1-3 m, 20/20 retina: %d/%d inside 3 sigma, RMS error/sigma %.2f, sigma / acuity's "
              "closed form %.2f, RMSE stereo %.4f m vs a person's from size %.4f m\n",
              inside, fused, rms_norm, rms_pred, std::sqrt(sq_stereo / fused), std::sqrt(sq_size / fused));
  EXPECT_GE(inside, fused - 1);
  EXPECT_GT(rms_norm, 0.5);
  EXPECT_LT(rms_norm, 1.4);
  EXPECT_GE(rms_pred, 1.0);
  EXPECT_LT(rms_pred, 1.5);
  EXPECT_LT(std::sqrt(sq_stereo / fused), std::sqrt(sq_size / fused) / 3);
}

}  // namespace
}  // namespace eyecatch::perception
