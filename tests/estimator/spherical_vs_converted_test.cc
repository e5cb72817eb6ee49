// Issue 17: "on a drag-free ball the spherical-measurement UKF and EKF end worse than the converted-
// measurement KF (50 vs 43 mm position RMSE over 20 seeds, same data)". On the simulated throw of
// simulated_throw.h (drag-free, z = [az, el, range] with its true R) they do not: the test below runs the
// three filters on the same 20 runs and asserts the spherical filters' position RMSE is at most the KF's,
// with the simulator's R and with R evaluated at the noisy measurement, as perception computes it.
// Measured when written (20 runs, RMSE over frames 1..): KF 68.1, EKF 65.1, UKF 65.1 mm (R true);
// KF 76.7, EKF 72.4, UKF 72.4 mm (R at the measured z).
// The sigma-point scaling, the iterated update, the NIS gate, the velocity prior and the process noise
// were each varied when this was written: none reverses the order (the first five frames carry a third of
// the squared error, alike for the three filters).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/ball_tracker.h"
#include "tests/estimator/simulated_throw.h"

namespace eyecatch::estimator {
namespace {

using namespace test;  // NOLINT

struct Result {
  double rmse = 0;  // position, over every frame after the first
};

// With r_at_measured, R is evaluated at the measured z (as perception computes it) instead of the truth.
BallMeasurement MeasureAt(const Scenario& s, const std::vector<Frame>& truth, std::size_t k, int run, bool r_at_measured) {
  BallMeasurement m = Measure(s, truth, k, run);
  if (!r_at_measured) return m;
  const Eigen::Vector3d p_meas = PointFromEyeSpherical<double>(m.z);
  const double ecc = std::acos(std::clamp(p_meas.normalized().x(), -1.0, 1.0));
  const double sigma = s.acuity_rad * (1.0 + ecc / s.e2_rad);
  const Eigen::Vector3d sd(sigma / std::cos(m.z[1]), sigma, s.depth_weber * m.z[2]);
  m.R = sd.cwiseAbs2().asDiagonal();
  return m;
}

Result Simulate(const Scenario& s, const TrackerOptions& o, int runs, bool r_at_measured) {
  double sq = 0;
  int n = 0;
  for (int run = 0; run < runs; ++run) {
    const std::vector<Frame> truth = SimulateTruth(s, FrameTimes(s), run);
    BallTracker tracker(o);
    for (std::size_t k = 0; k < truth.size(); ++k) {
      tracker.Update(MeasureAt(s, truth, k, run, r_at_measured));
      if (k == 0) continue;
      sq += (truth[k].x.head<3>() - tracker.estimate()->x.head<3>()).squaredNorm(), ++n;
    }
  }
  return {std::sqrt(sq / n)};
}

Result RunFilter(const Scenario& s, const char* filter, int runs, bool r_at_measured) {
  TrackerOptions o;
  o.filter = Parse<FilterKind>(filter).value();
  o.model = s.model;
  o.accel_noise_psd = s.q;
  return Simulate(s, o, runs, r_at_measured);
}

TEST(SphericalVsConverted, SphericalFiltersAreNoWorseThanTheKfOnTwentyRunsOfTheSameData) {
  const Scenario s;
  for (const bool r_at_measured : {false, true}) {
    SCOPED_TRACE(r_at_measured ? "R at the measured z" : "R true");
    const Result kf = RunFilter(s, "kf", 20, r_at_measured), ekf = RunFilter(s, "ekf", 20, r_at_measured);
    const Result ukf = RunFilter(s, "ukf", 20, r_at_measured);
    std::printf("%s: position RMSE over 20 runs: kf %.2f mm, ekf %.2f mm, ukf %.2f mm\n",
                r_at_measured ? "R at the measured z" : "R true", 1e3 * kf.rmse, 1e3 * ekf.rmse, 1e3 * ukf.rmse);
    EXPECT_LE(ukf.rmse, kf.rmse);
    EXPECT_LE(ekf.rmse, kf.rmse);
    EXPECT_NEAR(ekf.rmse, ukf.rmse, 1e-3);  // no drag: the two spherical filters agree to a millimetre
  }
}

}  // namespace
}  // namespace eyecatch::estimator
