// The swept-cap fit against closed forms: a pixel's share of a cap swept along a streak by brute-force
// integration over the pixel and the exposure, the swept cap recovered from exact coverages (either
// sign of the streak), and its covariance against Monte Carlo.

#include "perception/swept_cap_fit.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "tests/perception/coverage_samples.h"

namespace eyecatch::perception {
namespace {

struct Streak {
  Eigen::Vector3d axis;  // at mid-exposure
  double rho;
  Eigen::Vector2d s;     // in (t_az, t_el) at axis
  Eigen::Vector3d At(double tau) const {
    Eigen::Vector3d t_az, t_el;
    AzElTangents(axis, &t_az, &t_el);
    return (axis + tau * (s.x() * t_az + s.y() * t_el)).normalized();
  }
};

// The fraction of pixel (x, y) and of the exposure in which its rays fall inside the moving cap.
double ExactCoverage(const CameraModel& camera, int x, int y, const Streak& st, int n = 12, int times = 48) {
  std::vector<Eigen::Vector3d> axes;
  for (int k = 0; k < times; ++k) axes.push_back(st.At((k + 0.5) / times - 0.5));
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d r = camera.PixelToRay({x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n});
      for (const Eigen::Vector3d& a : axes) inside += AngleBetween(r, a) < st.rho;
    }
  }
  return static_cast<double>(inside) / (n * n * times);
}

using Samples = testing::Samples;

// Every pixel within `margin` pixels of the swept cap, inside or at its edge, with its exact coverage
// (measured, edge, where it is neither 0 nor 1).
Samples MakeSamples(const CameraModel& camera, const Streak& st, double margin) {
  const Eigen::Vector2d c = *camera.RayToPixel(st.axis);
  const int reach = static_cast<int>(std::ceil((2.0 * st.rho + st.s.norm()) / camera.PixelAngularSize(c))) + 6;
  auto near = [&](int x, int y, const Eigen::Vector3d& ray) {
    double nearest = kPi;
    for (int k = 0; k <= 32; ++k) nearest = std::min(nearest, AngleBetween(ray, st.At(k / 32.0 - 0.5)));
    return nearest - st.rho <= margin * camera.PixelAngularSize({double(x), double(y)});
  };
  Samples out = testing::Collect(camera, c, reach, near, [&](int x, int y) { return ExactCoverage(camera, x, y, st); });
  for (CoverageSample& p : out.samples) p.edge = p.alpha > 0.0f && p.alpha < 1.0f;
  return out;
}

using testing::Case;
using testing::Cases;

SweptCapOptions Options(double px) {
  SweptCapOptions o;
  o.fit.tolerance_rad = 1e-4 * px;
  o.spacing_rad = 0.25 * px;
  o.max_positions = 64;
  return o;
}

// A streak of `len_px` pixels at `angle` (from azimuth) on a ball of `r_px`.
Streak Make(const Case& k, double r_px, double len_px, double angle) {
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  return {k.axis, r_px * px, len_px * px * Eigen::Vector2d(std::cos(angle), std::sin(angle))};
}

TEST(SweptCapFit, PredictedCoverageIsThePixelsShareOfTheMovingCap) {
  for (const Case& k : Cases()) {
    const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
    for (const auto& [r_px, len_px] : {std::pair{1.5, 4.0}, {4.0, 0.0}, {4.0, 10.0}}) {
      const Streak st = Make(k, r_px, len_px, 0.6);
      const Samples s = MakeSamples(*k.camera, st, 1.5);
      ASSERT_FALSE(s.samples.empty());
      const int positions = Options(px).max_positions;
      double worst = 0.0, sum = 0.0;
      for (std::size_t i = 0; i < s.samples.size(); ++i) {
        const double e = std::abs(SweptCapCoverage(s.samples[i], st.axis, st.rho, st.s, positions) - s.exact[i]);
        worst = std::max(worst, e);
        sum += e;
      }
      // The cap's model averaged over the exposure: as close as the still cap's (cap_fit_test).
      EXPECT_LT(worst, 0.05) << k.name << " r " << r_px << " L " << len_px;
      EXPECT_LT(sum / s.samples.size(), 0.01) << k.name << " r " << r_px << " L " << len_px;
    }
  }
}

TEST(SweptCapFit, RecoversTheStreakFromExactCoveragesWhateverItsSign) {
  for (const Case& k : Cases()) {
    const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
    for (const auto& [r_px, len_px, angle] : {std::tuple{2.0, 3.0, 0.3}, {4.0, 8.0, 2.0}, {6.0, 15.0, -1.0}}) {
      const Streak st = Make(k, r_px, len_px, angle);
      const Samples s = MakeSamples(*k.camera, st, 2.0);
      for (const double sign : {1.0, -1.0}) {
        // Started as the moments would: 0.4 px off, the radius 10% large, the streak 20% short and turned.
        const Eigen::Vector3d start = (k.axis + 0.4 * px * k.axis.unitOrthogonal()).normalized();
        const Eigen::Vector2d s0 = sign * 0.8 * (Eigen::Rotation2Dd(0.15) * st.s);
        const auto fit = FitSweptCap(s.samples, start, 1.1 * st.rho, s0, Options(px));
        ASSERT_TRUE(fit) << k.name;
        const std::string at = k.name + " r " + std::to_string(r_px) + " L " + std::to_string(len_px);
        EXPECT_LT(AngleBetween(fit->axis, k.axis) / px, 0.05) << at;
        EXPECT_LT(std::abs(fit->rho - st.rho) / px, 0.05) << at;
        // The streak to a tenth of a pixel, with the sign it started from.
        EXPECT_LT((fit->streak - sign * st.s).norm() / px, 0.1) << at << " sign " << sign;
        EXPECT_NEAR(fit->inside_fraction, 1.0, 0.02) << at;
      }
    }
  }
}

TEST(SweptCapFit, CovarianceMatchesMonteCarlo) {
  // Exact coverages plus independent noise of sigma 0.1: the spread of the fitted streak over 200
  // seeded draws is what the fit reports (NEES over the 5 parameters near 5).
  const Case k = Cases()[1];
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  const Streak st = Make(k, 3.0, 6.0, 0.8);
  const Samples s = MakeSamples(*k.camera, st, 2.0);
  Eigen::Vector3d t_az, t_el;
  AzElTangents(k.axis, &t_az, &t_el);
  const int trials = 200;
  double nees = 0.0;
  Eigen::Matrix<double, 5, 5> scatter = Eigen::Matrix<double, 5, 5>::Zero(), reported = scatter;
  for (int t = 0; t < trials; ++t) {
    RandomStream rng(11, StreamPurpose::kTest, {static_cast<std::uint64_t>(t)});
    std::vector<CoverageSample> noisy = s.samples;
    for (auto& p : noisy) p.alpha += static_cast<float>(0.1 * rng.Normal());
    const auto fit = FitSweptCap(noisy, k.axis, st.rho, st.s, Options(px));
    ASSERT_TRUE(fit);
    const Eigen::Vector3d d = fit->axis - k.axis;
    Eigen::Matrix<double, 5, 1> e;
    e << d.dot(t_az), d.dot(t_el), fit->rho - st.rho, fit->streak - st.s;
    nees += e.dot(fit->cov.inverse() * e);
    scatter += e * e.transpose();
    reported += fit->cov;
  }
  nees /= trials, scatter /= trials, reported /= trials;
  EXPECT_NEAR(nees, 5.0, 0.9);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(scatter(i, i) / reported(i, i), 1.0, 0.3) << i;
}

TEST(SweptCapFit, AStillBallIsNotResolvedAsAStreak) {
  // No motion, noisy coverages: the fitted streak's anisotropy is within 3 sigma of zero (unresolved)
  // in nearly every draw, and the bound it gives is a pixel or two.
  const Case k = Cases()[0];
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  const Streak st = Make(k, 4.0, 0.0, 0.0);
  const Samples s = MakeSamples(*k.camera, st, 2.0);
  int unresolved = 0, fitted = 0;
  double longest_bound = 0.0;
  for (int t = 0; t < 100; ++t) {
    RandomStream rng(13, StreamPurpose::kTest, {static_cast<std::uint64_t>(t)});
    std::vector<CoverageSample> noisy = s.samples;
    for (auto& p : noisy) p.alpha += static_cast<float>(0.1 * rng.Normal());
    const auto fit = FitSweptCap(noisy, k.axis, st.rho, Eigen::Vector2d(px, 0.0), Options(px));
    if (!fit) continue;
    ++fitted;
    unresolved += !StreakResolved(*fit, 3.0);
    longest_bound = std::max(longest_bound, StreakBound(*fit, 3.0) / px);
  }
  EXPECT_GE(fitted, 95);
  EXPECT_GE(unresolved, fitted * 97 / 100);
  EXPECT_LT(longest_bound, 2.5);
}

TEST(SweptCapFit, AStreakBeyondItsNoiseIsResolved) {
  // A 3 px streak on a 4 px ball under the same noise: resolved in nearly every draw.
  const Case k = Cases()[0];
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  const Streak st = Make(k, 4.0, 3.0, 0.5);
  const Samples s = MakeSamples(*k.camera, st, 2.0);
  int resolved = 0;
  for (int t = 0; t < 100; ++t) {
    RandomStream rng(17, StreamPurpose::kTest, {static_cast<std::uint64_t>(t)});
    std::vector<CoverageSample> noisy = s.samples;
    for (auto& p : noisy) p.alpha += static_cast<float>(0.1 * rng.Normal());
    const auto fit = FitSweptCap(noisy, k.axis, st.rho, 0.5 * st.s, Options(px));
    resolved += fit && StreakResolved(*fit, 3.0);
  }
  EXPECT_GE(resolved, 95);
}

}  // namespace
}  // namespace eyecatch::perception
