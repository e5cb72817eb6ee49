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
  std::vector<int> nis_dof;       // the NIS's degrees of freedom summed over the runs, per checkpoint
  double position_rmse_m = 0;     // over all runs and frames after the first
  double velocity_rmse_mps = 0;   // ... and of the velocity
  double late_velocity_rmse_mps = 0;  // of the velocity from 0.4 s on (the direction of flight known)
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
  mc.nis_dof.assign(s.checkpoints.size(), 0);
  double sq = 0, sq_v = 0, sq_late = 0;
  int n = 0, n_late = 0;
  for (int run = 0; run < kRuns; ++run) {
    const std::vector<Frame> truth = SimulateTruth(s, times, run);
    BallTracker tracker(o);
    for (std::size_t k = 0; k < truth.size(); ++k) {
      const UpdateReport report = tracker.Update(Measure(s, truth, k, run));
      if (report.outcome == MeasurementOutcome::kRejected) ++mc.rejected;
      const BallEstimate& e = *tracker.estimate();
      const Vector6d err = truth[k].x - e.x;
      if (k > 0) sq += err.head<3>().squaredNorm(), sq_v += err.tail<3>().squaredNorm(), ++n;
      if (truth[k].t_s >= 0.4 - 1e-9) sq_late += err.tail<3>().squaredNorm(), ++n_late;
      for (std::size_t c = 0; c < s.checkpoints.size(); ++c) {
        if (std::abs(truth[k].t_s - s.checkpoints[c]) > 1e-9) continue;
        mc.nees[c] += err.dot(e.P.ldlt().solve(err)) / kRuns;
        mc.nis[c] += report.nis / kRuns;
        mc.nis_dof[c] += report.dof;
      }
    }
  }
  mc.position_rmse_m = std::sqrt(sq / n);
  mc.velocity_rmse_mps = std::sqrt(sq_v / n);
  mc.late_velocity_rmse_mps = std::sqrt(sq_late / n_late);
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

// The NIS band of a checkpoint: the sum over the runs of chi-square variables of each one's degrees
// of freedom (3, or with retinal motion 4 or 5) is chi-square with their sum.
void ExpectConsistent(const Scenario& s, const MonteCarlo& mc) {
  const ChiSquareBand nees = MeanChiSquareBand(6, kRuns, 0.99);
  for (std::size_t c = 0; c < s.checkpoints.size(); ++c) {
    const int dof = mc.nis_dof[c];
    const ChiSquareBand nis{ChiSquareQuantile(0.005, dof) / kRuns, ChiSquareQuantile(0.995, dof) / kRuns};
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

namespace eyecatch::estimator {
namespace {

using namespace test;  // NOLINT

// The velocity half of the report's Eq. 1: each measurement also carries the ball's retinal motion over
// a 10 ms exposure, its sign dropped (a streak has none; the tracker takes the one its prediction
// favours, or keeps only the streak's line). The filters stay consistent with the 5-D measurement
// (NIS of 5 degrees of freedom, 4 with the line only), and the velocity estimate improves on positions alone (today 0.957
// against 1.011 m/s RMS over the flight, 0.160 against 0.164 from 0.4 s: a person's motion sense, 6.5%
// of the retinal speed, adds little to a well-pursued ball's positions once the flight is known).
TEST(Consistency, RetinalMotionKeepsTheFiltersConsistentAndSharpensTheVelocity) {
  Scenario s;
  s.exposure_s = 0.01;
  for (const char* filter : {"ukf", "ekf"}) {
    SCOPED_TRACE(filter);
    const MonteCarlo mc = RunMonteCarlo(s, filter);
    Print(std::string(filter) + " motion", mc);
    ExpectConsistent(s, mc);
  }
  Scenario still;
  const MonteCarlo with = RunMonteCarlo(s, "ukf"), without = RunMonteCarlo(still, "ukf");
  std::printf("velocity RMSE: with motion %.4f m/s, without %.4f m/s; from 0.4 s: %.4f and %.4f m/s\n",
              with.velocity_rmse_mps, without.velocity_rmse_mps, with.late_velocity_rmse_mps,
              without.late_velocity_rmse_mps);
  EXPECT_LT(with.velocity_rmse_mps, 0.97 * without.velocity_rmse_mps);
  EXPECT_LT(with.late_velocity_rmse_mps, without.late_velocity_rmse_mps);
}

// The sign of a streak's rate is the tracker's to choose: a measurement and its sign-flipped twin give
// the same estimate.
TEST(Consistency, AStreaksSignDoesNotMatter) {
  Scenario s;
  s.exposure_s = 0.01;
  const std::vector<double> times = FrameTimes(s);
  const std::vector<Frame> truth = SimulateTruth(s, times, 0);
  TrackerOptions o;
  BallTracker a(o), b(o);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    BallMeasurement m = Measure(s, truth, k, 0), flipped = m;
    flipped.motion->rate = -m.motion->rate;
    a.Update(m);
    b.Update(flipped);
    EXPECT_LT((a.estimate()->x - b.estimate()->x).norm(), 1e-9) << truth[k].t_s;
  }
}

}  // namespace
}  // namespace eyecatch::estimator
