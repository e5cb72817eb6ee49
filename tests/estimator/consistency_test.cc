// Consistency by Monte Carlo: 100 seeded runs of the simulated throw of simulated_throw.h, whose
// truth follows the filter's own process model and whose measurements come from an explicit eye-frame
// noise model (no rendering).
// At each of 10 checkpoints the NEES and NIS averaged over the runs must lie in their two-sided 99%
// chi-square bands (6 x 100 and 3 x 100 degrees of freedom, divided by 100).

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator/ball_tracker.h"
#include "estimator/chi_square.h"
#include "tests/estimator/simulated_throw.h"

namespace eyecatch::estimator {
namespace {

using namespace test;  // NOLINT

constexpr int kRuns = 100;
struct MonteCarlo {
  std::vector<double> nees, nis;  // means over the runs, per checkpoint
  double position_rmse_m = 0;     // over all runs and frames after the first
  int rejected = 0;
};

MonteCarlo RunMonteCarlo(const Scenario& s, const std::string& filter, int iterations = 2) {
  TrackerOptions o;
  o.update_iterations = iterations;
  o.filter = Parse<FilterKind>(filter).value();
  o.model = s.model;
  o.accel_noise_psd = s.q;
  const std::vector<double> times = FrameTimes(s);
  MonteCarlo mc;
  mc.nees.assign(s.checkpoints.size(), 0.0);
  mc.nis.assign(s.checkpoints.size(), 0.0);
  double sq = 0;
  int n = 0;
  for (int run = 0; run < kRuns; ++run) {
    const std::vector<Frame> truth = SimulateTruth(s, times, run);
    BallTracker tracker(o);
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const UpdateReport report = tracker.Update(Measure(s, truth, k, run));
      if (report.outcome == MeasurementOutcome::kRejected) ++mc.rejected;
      const BallEstimate& e = *tracker.estimate();
      const Vector6d err = truth[k].x - e.x;
      if (k > 0) sq += err.head<3>().squaredNorm(), ++n;
      for (std::size_t c = 0; c < s.checkpoints.size(); ++c) {
        if (std::abs(truth[k].t_s - s.checkpoints[c]) > 1e-9) continue;
        mc.nees[c] += err.dot(e.P.ldlt().solve(err)) / kRuns;
        mc.nis[c] += report.nis / kRuns;
      }
    }
  }
  mc.position_rmse_m = std::sqrt(sq / n);
  return mc;
}

void Print(const std::string& name, const MonteCarlo& mc) {
  std::string line = name + " NEES";
  char buf[32];
  for (double v : mc.nees) std::snprintf(buf, sizeof buf, " %.2f", v), line += buf;
  line += " | NIS";
  for (double v : mc.nis) std::snprintf(buf, sizeof buf, " %.2f", v), line += buf;
  std::snprintf(buf, sizeof buf, " | RMSE %.5f m", mc.position_rmse_m);
  std::printf("%s%s rejected %d\n", line.c_str(), buf, mc.rejected);
}

TEST(Consistency, BandsAreTheChiSquareQuantiles) {
  const ChiSquareBand nees = MeanChiSquareBand(6, kRuns, 0.99), nis = MeanChiSquareBand(3, kRuns, 0.99);
  EXPECT_NEAR(nees.lo, 5.15, 0.005);
  EXPECT_NEAR(nees.hi, 6.93, 0.005);
  EXPECT_NEAR(nis.lo, 2.41, 0.01);
  EXPECT_NEAR(nis.hi, 3.67, 0.01);
}

void ExpectConsistent(const Scenario& s, const MonteCarlo& mc) {
  const ChiSquareBand nees = MeanChiSquareBand(6, kRuns, 0.99), nis = MeanChiSquareBand(3, kRuns, 0.99);
  for (std::size_t c = 0; c < s.checkpoints.size(); ++c) {
    EXPECT_TRUE(nees.Contains(mc.nees[c])) << "t " << s.checkpoints[c] << " NEES " << mc.nees[c];
    EXPECT_TRUE(nis.Contains(mc.nis[c])) << "t " << s.checkpoints[c] << " NIS " << mc.nis[c];
  }
}

// The seed was fixed before the first run. With 99% bands at 10 correlated checkpoints a consistent
// filter still leaves a band now and then (other seeds: one checkpoint of six seeds at 7.10).
TEST(Consistency, UkfNeesAndNisLieInTheirBandsAtEveryCheckpoint) {
  const Scenario s;
  const MonteCarlo mc = RunMonteCarlo(s, "ukf");
  Print("ukf", mc);
  ExpectConsistent(s, mc);
}

TEST(Consistency, EkfAndKfAreConsistentOnTheGravityModel) {
  const Scenario s;
  for (const char* filter : {"ekf", "kf"}) {
    SCOPED_TRACE(filter);
    const MonteCarlo mc = RunMonteCarlo(s, filter);
    Print(filter, mc);
    ExpectConsistent(s, mc);
  }
}

TEST(Consistency, UkfStaysConsistentWithQuadraticDrag) {
  Scenario s;
  s.model.drag_k = BallisticParams::DragK(0.47, 0.035, 0.057);  // a smooth sphere of the default ball
  const MonteCarlo mc = RunMonteCarlo(s, "ukf");
  Print("ukf drag", mc);
  ExpectConsistent(s, mc);
}

// The converted measurements of the KF carry a covariance evaluated at the noisy measurement, which
// biases its range (a known weakness of converted-measurement filters); the UKF filters the
// eye-frame measurement itself.
TEST(Consistency, UkfPositionErrorIsBelowTheKalmanFilters) {
  const Scenario s;
  const MonteCarlo ukf = RunMonteCarlo(s, "ukf"), kf = RunMonteCarlo(s, "kf");
  std::printf("position RMSE: ukf %.5f m, kf %.5f m (ukf / kf = %.3f)\n", ukf.position_rmse_m, kf.position_rmse_m,
              ukf.position_rmse_m / kf.position_rmse_m);
  EXPECT_LT(ukf.position_rmse_m, kf.position_rmse_m);
}

// Why the tracker iterates its update: right after the start the prediction is centimetres off the
// measured ray (the velocity is still the prior's) and a single linearisation at it tilts the
// posterior's range needle; the standard UKF is then overconfident, the iterated one is not.
TEST(Consistency, StandardUpdateIsOverconfidentRightAfterTheStartAndTheIteratedOneIsNot) {
  Scenario s;
  s.checkpoints = {0.01, 0.02, 0.03, 0.04};
  const ChiSquareBand band = MeanChiSquareBand(6, kRuns, 0.99);
  const MonteCarlo standard = RunMonteCarlo(s, "ukf", 1), iterated = RunMonteCarlo(s, "ukf", 2);
  Print("ukf standard", standard);
  Print("ukf iterated", iterated);
  for (std::size_t c = 0; c < s.checkpoints.size(); ++c) {
    EXPECT_GT(standard.nees[c], band.hi) << s.checkpoints[c];
    EXPECT_TRUE(band.Contains(iterated.nees[c])) << s.checkpoints[c] << " " << iterated.nees[c];
  }
  EXPECT_LT(iterated.position_rmse_m, standard.position_rmse_m);
}

}  // namespace
}  // namespace eyecatch::estimator
