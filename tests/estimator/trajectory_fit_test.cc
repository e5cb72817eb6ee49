#include "estimator/trajectory_fit.h"

#include <cmath>

#include <gtest/gtest.h>

#include "estimator/ball_tracker.h"
#include "estimator/chi_square.h"
#include "tests/estimator/simulated_throw.h"

namespace eyecatch::estimator {
namespace {

using namespace test;  // NOLINT

// Exact measurements of a flight on the model itself: the fit recovers it.
TEST(TrajectoryFit, RecoversTheFlightFromExactMeasurements) {
  for (double drag_k : {0.0, BallisticParams::DragK(0.47, 0.035, 0.057)}) {
    Scenario s;
    s.q = 0.0;
    s.model.drag_k = drag_k;
    const std::vector<Frame> truth = SimulateTruth(s, FrameTimes(s), 0);
    std::vector<BallMeasurement> ms;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      BallMeasurement m = Measure(s, truth, k, 0);
      m.z = EyeSphericalFromPoint<double>(Eigen::Vector3d(m.X_WE.inverse() * Eigen::Vector3d(truth[k].x.head<3>())));
      ms.push_back(m);
    }
    TrajectoryFitOptions o;
    o.model = s.model;
    const TrajectoryFit fit = FitTrajectory(ms, o);
    ASSERT_TRUE(fit.ok) << fit.reason;
    EXPECT_EQ(fit.measurements, static_cast<int>(ms.size()));
    EXPECT_EQ(fit.outliers, 0);
    EXPECT_LT((fit.x0 - truth.front().x).norm(), 1e-8) << "drag " << drag_k;
    EXPECT_LT((fit.StateAt(truth.back().t_s) - truth.back().x).norm(), 1e-7) << "drag " << drag_k;
  }
}

// Over 100 noisy flights without process noise the fitted start state is consistent with its
// covariance (mean NEES in the 99% band of 6 x 100 degrees of freedom), and the reference beats the
// filter, which sees only the past.
TEST(TrajectoryFit, IsConsistentAndBeatsTheFilter) {
  Scenario s;
  s.q = 0.0;
  const std::vector<double> times = FrameTimes(s);
  TrajectoryFitOptions o;
  o.model = s.model;
  TrackerOptions to;
  to.model = s.model;
  to.accel_noise_psd = 1e-4;
  const int runs = 100;
  double nees = 0, sq_fit = 0, sq_filter = 0;
  int n = 0;
  for (int run = 0; run < runs; ++run) {
    const std::vector<Frame> truth = SimulateTruth(s, times, run);
    std::vector<BallMeasurement> ms;
    BallTracker tracker(to);
    for (std::size_t k = 0; k < truth.size(); ++k) ms.push_back(Measure(s, truth, k, run));
    const TrajectoryFit fit = FitTrajectory(ms, o);
    ASSERT_TRUE(fit.ok) << fit.reason;
    const Vector6d e = truth.front().x - fit.x0;
    nees += e.dot(fit.P0.ldlt().solve(e)) / runs;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      tracker.Update(ms[k]);
      sq_fit += (fit.StateAt(truth[k].t_s).head<3>() - truth[k].x.head<3>()).squaredNorm();
      sq_filter += (tracker.estimate()->p_W() - truth[k].x.head<3>()).squaredNorm();
      ++n;
    }
  }
  const ChiSquareBand band = MeanChiSquareBand(6, runs, 0.99);
  EXPECT_TRUE(band.Contains(nees)) << nees;
  std::printf("reference RMSE %.4f m, filter %.4f m, NEES of x0 %.2f\n", std::sqrt(sq_fit / n),
              std::sqrt(sq_filter / n), nees);
  EXPECT_LT(sq_fit, 0.5 * sq_filter);
}

TEST(TrajectoryFit, DropsAnOutlier) {
  Scenario s;
  s.q = 0.0;
  const std::vector<Frame> truth = SimulateTruth(s, FrameTimes(s), 3);
  std::vector<BallMeasurement> ms;
  for (std::size_t k = 0; k < truth.size(); ++k) ms.push_back(Measure(s, truth, k, 3));
  TrajectoryFitOptions o;
  o.model = s.model;
  const TrajectoryFit clean = FitTrajectory(ms, o);
  ms[20].z[0] += 0.05;  // 50 mrad off: a distractor
  const TrajectoryFit fit = FitTrajectory(ms, o);
  ASSERT_TRUE(fit.ok && clean.ok);
  EXPECT_GE(fit.outliers, 1);
  EXPECT_LT((fit.x0 - clean.x0).norm(), 0.02);
}

TEST(TrajectoryFit, TooFewMeasurementsIsAValueNotAnAbort) {
  const TrajectoryFit fit = FitTrajectory({BallMeasurement{}}, TrajectoryFitOptions{});
  EXPECT_FALSE(fit.ok);
  EXPECT_FALSE(fit.reason.empty());
}

}  // namespace
}  // namespace eyecatch::estimator
