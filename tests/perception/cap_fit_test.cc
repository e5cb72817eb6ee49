// The cap fit against closed forms: a pixel's share of a spherical cap by brute-force integration,
// the cap recovered from exact coverages, and its covariance against Monte Carlo.

#include "perception/cap_fit.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "tests/perception/coverage_samples.h"

namespace eyecatch::perception {
namespace {

// The fraction of pixel (x, y) whose rays fall inside the cap, on an n x n grid over the pixel.
double ExactCoverage(const CameraModel& camera, int x, int y, const Eigen::Vector3d& axis, double rho, int n = 48) {
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d uv(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n);
      inside += AngleBetween(camera.PixelToRay(uv), axis) < rho;
    }
  }
  return static_cast<double>(inside) / (n * n);
}

using testing::SampleAt;
using Scene = testing::Samples;

// Every pixel within `margin` pixels of the cap's edge, with its exact coverage.
Scene MakeSamples(const CameraModel& camera, const Eigen::Vector3d& axis, double rho, double margin) {
  const Eigen::Vector2d c = *camera.RayToPixel(axis);
  const int reach = static_cast<int>(std::ceil(4.0 * rho / camera.PixelAngularSize(c))) + 4;
  auto near_edge = [&](int x, int y, const Eigen::Vector3d& ray) {
    return std::abs(AngleBetween(ray, axis) - rho) <= margin * camera.PixelAngularSize({double(x), double(y)});
  };
  return testing::Collect(camera, c, reach, near_edge, [&](int x, int y) { return ExactCoverage(camera, x, y, axis, rho); });
}

using testing::Case;
using testing::Cases;

TEST(CapFit, PredictedCoverageIsThePixelsShareOfTheCap) {
  for (const Case& k : Cases()) {
    const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
    for (double r_px : {0.6, 1.0, 2.5, 8.0}) {
      const Scene s = MakeSamples(*k.camera, k.axis, r_px * px, 2.0);
      ASSERT_FALSE(s.samples.empty());
      double worst = 0.0, sum = 0.0;
      for (std::size_t i = 0; i < s.samples.size(); ++i) {
        const double e = std::abs(CapCoverage(s.samples[i], k.axis, r_px * px) - s.exact[i]);
        worst = std::max(worst, e);
        sum += e;
      }
      // The straight-edge model with its curvature term (and sub-pixels on small caps) is within a few
      // percent of a pixel everywhere and far closer on average.
      EXPECT_LT(worst, 0.05) << k.name << " r " << r_px;
      EXPECT_LT(sum / s.samples.size(), 0.01) << k.name << " r " << r_px;
    }
  }
}

TEST(CapFit, RecoversTheCapFromExactCoverages) {
  for (const Case& k : Cases()) {
    const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
    for (double r_px : {1.0, 3.0, 10.0}) {
      const double rho = r_px * px;
      const Scene s = MakeSamples(*k.camera, k.axis, rho, 2.5);
      // Start half a pixel off and 15% too large.
      const Eigen::Vector3d start = (k.axis + 0.5 * px * k.axis.unitOrthogonal()).normalized();
      const auto fit = FitCap(s.samples, start, 1.15 * rho, CapFitOptions{});
      ASSERT_TRUE(fit) << k.name;
      // To a few hundredths of a pixel: what the footprint's linearisation leaves on pixels 3x longer
      // one way than the other.
      EXPECT_LT(AngleBetween(fit->axis, k.axis) / px, 0.05) << k.name << " r " << r_px;
      EXPECT_LT(std::abs(fit->rho - rho) / px, 0.05) << k.name << " r " << r_px;
      EXPECT_NEAR(fit->visible_fraction, 1.0, 0.02);
      EXPECT_EQ(fit->hidden_pixels, 0);
    }
  }
}

TEST(CapFit, CovarianceMatchesMonteCarlo) {
  // Exact coverages plus independent noise of sigma 0.1 (the prior's value): the spread of the fits
  // over 400 seeded draws is what the fit reports (NEES over 3 dof, averaged, near 3).
  const Case k = Cases()[1];
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  const double rho = 3.0 * px;
  const Scene s = MakeSamples(*k.camera, k.axis, rho, 2.5);
  Eigen::Vector3d t_az, t_el;
  AzElTangents(k.axis, &t_az, &t_el);
  const int trials = 400;
  double nees = 0.0;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero(), reported = Eigen::Matrix3d::Zero();
  for (int t = 0; t < trials; ++t) {
    RandomStream rng(7, StreamPurpose::kTest, {static_cast<std::uint64_t>(t)});
    std::vector<CoverageSample> noisy = s.samples;
    for (auto& p : noisy) p.alpha += static_cast<float>(0.1 * rng.Normal());
    const auto fit = FitCap(noisy, k.axis, rho, CapFitOptions{});
    ASSERT_TRUE(fit);
    const Eigen::Vector3d d = fit->axis - k.axis;
    const Eigen::Vector3d e(d.dot(t_az), d.dot(t_el), fit->rho - rho);
    nees += e.dot(fit->cov.inverse() * e);
    scatter += e * e.transpose();
    reported += fit->cov;
  }
  nees /= trials;
  scatter /= trials;
  reported /= trials;
  EXPECT_NEAR(nees, 3.0, 0.5);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(scatter(i, i) / reported(i, i), 1.0, 0.25) << i;
}

TEST(CapFit, ANearPriorHoldsWithFewPixels) {
  // A handful of pixels cannot prove a noise below the prior: sigma stays near prior_sigma.
  const Case k = Cases()[0];
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  const Scene s = MakeSamples(*k.camera, k.axis, 1.0 * px, 1.0);
  const auto fit = FitCap(s.samples, k.axis, 1.0 * px, CapFitOptions{});
  ASSERT_TRUE(fit);
  EXPECT_GT(fit->sigma, 0.5 * CapFitOptions{}.prior_sigma);
}

TEST(CapFit, HiddenPixelsAreTrimmedNotFitted) {
  // A part of the cap hidden (coverage 0 beyond a chord at 0.3 rho from the centre), its pixels given
  // as known to show no ball, except near the hidden edge (which the detector leaves out, keeping the
  // pixels along the visible arc): started near the truth, the fit keeps the cap the visible arc says
  // and reports the seen share.
  const Case k = Cases()[0];
  const double px = k.camera->PixelAngularSize(*k.camera->RayToPixel(k.axis));
  const double rho = 6.0 * px;
  Eigen::Vector3d t_az, t_el;
  AzElTangents(k.axis, &t_az, &t_el);
  Scene s = MakeSamples(*k.camera, k.axis, rho, 2.5);
  const Eigen::Vector2d c = *k.camera->RayToPixel(k.axis);
  std::vector<CoverageSample> all;
  // Every pixel of the cap's box: the inside ones are known 1 unless hidden, the edge ones as made.
  for (int y = static_cast<int>(c.y()) - 9; y <= static_cast<int>(c.y()) + 9; ++y) {
    for (int x = static_cast<int>(c.x()) - 9; x <= static_cast<int>(c.x()) + 9; ++x) {
      const Eigen::Vector3d r = k.camera->PixelToRay({double(x), double(y)});
      const double a = ExactCoverage(*k.camera, x, y, k.axis, rho, 24);
      CoverageSample p = SampleAt(*k.camera, x, y, static_cast<float>(a));
      p.edge = a > 0.0 && a < 1.0;
      if ((r - k.axis).dot(t_az) > 0.3 * rho) {  // hidden
        if (AngleBetween(r, k.axis) > rho - 1.5 * px) continue;
        p.alpha = 0.0f, p.edge = false;
      }
      all.push_back(p);
    }
  }
  const auto fit = FitCap(all, (k.axis + 0.3 * px * t_el).normalized(), 1.05 * rho, CapFitOptions{});
  ASSERT_TRUE(fit);
  EXPECT_LT(AngleBetween(fit->axis, k.axis) / px, 0.05);
  EXPECT_LT(std::abs(fit->rho - rho) / px, 0.05);
  EXPECT_GT(fit->hidden_pixels, 5);
  // Seen, of the part of the cap on the given pixels: clearly less than all (the deep hidden pixels
  // are among them).
  EXPECT_LT(fit->visible_fraction, 0.93);
}

}  // namespace
}  // namespace eyecatch::perception
