#include "estimator/ball_tracker.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/random.h"
#include "tests/estimator/simulated_throw.h"

namespace eyecatch::estimator {
namespace {

using test::Frame;
using test::Scenario;

struct Throw {
  Scenario s;
  std::vector<Frame> truth;
  std::vector<BallMeasurement> ms;
  explicit Throw(int run = 0) {
    truth = test::SimulateTruth(s, test::FrameTimes(s), run);
    for (std::size_t k = 0; k < truth.size(); ++k) ms.push_back(test::Measure(s, truth, k, run));
  }
};

void ExpectSameBelief(const BallEstimate& a, const BallEstimate& b, double tol) {
  EXPECT_NEAR(a.t_s, b.t_s, 1e-12);
  EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), tol);
  EXPECT_LE((a.P - b.P).cwiseAbs().maxCoeff(), tol);
}

class EveryFilter : public ::testing::TestWithParam<FilterKind> {};

TEST_P(EveryFilter, InitialisesFromTheFirstMeasurementAndConverges) {
  TrackerOptions o;
  o.filter = GetParam();
  BallTracker tracker(o);
  EXPECT_FALSE(tracker.estimate().has_value());
  const Throw th;
  const UpdateReport first = tracker.Update(th.ms[0]);
  EXPECT_EQ(first.outcome, MeasurementOutcome::kInitialised);
  ASSERT_TRUE(tracker.estimate());
  EXPECT_EQ(tracker.estimate()->v_W(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(tracker.estimate()->P(3, 3), 16.0, 1e-12);
  EXPECT_LT((tracker.estimate()->p_W() - th.s.p0).norm(), 0.3 * 2);
  for (std::size_t k = 1; k < th.ms.size(); ++k) {
    const UpdateReport r = tracker.Update(th.ms[k]);
    EXPECT_TRUE(std::isfinite(r.nis));
  }
  const BallEstimate& e = *tracker.estimate();
  EXPECT_LT((e.p_W() - th.truth.back().x.head<3>()).norm(), 0.05);
  EXPECT_LT((e.v_W() - th.truth.back().x.tail<3>()).norm(), 0.5);
}
INSTANTIATE_TEST_SUITE_P(Filters, EveryFilter, ::testing::Values(FilterKind::kUkf, FilterKind::kEkf, FilterKind::kKf));

TEST(BallTracker, WithoutMeasurementsItOnlyPredictsAndGrowsUncertain) {
  BallTracker tracker{TrackerOptions{}};
  const Throw th;
  for (int k = 0; k <= 30; ++k) tracker.Update(th.ms[k]);
  const BallEstimate at_last = *tracker.estimate();
  double sigma = at_last.PositionSigma();
  for (int k = 31; k <= 60; ++k) {
    tracker.PredictTo(0.01 * k);
    const double s = tracker.estimate()->PositionSigma();
    EXPECT_GT(s, sigma);
    sigma = s;
  }
  EXPECT_DOUBLE_EQ(tracker.estimate()->t_s, 0.6);
  ExpectSameBelief(*tracker.posterior(), at_last, 0.0);  // the posterior is untouched
}

TEST(BallTracker, GateRejectsAnOutlierAndReportsItsNis) {
  BallTracker tracker{TrackerOptions{}};
  const Throw th;
  for (int k = 0; k < 40; ++k) tracker.Update(th.ms[k]);
  const BallEstimate before = *tracker.posterior();
  BallMeasurement outlier = th.ms[40];
  outlier.z[2] += 1.5;  // a blob of the wrong size: 1.5 m too far
  const UpdateReport r = tracker.Update(outlier);
  EXPECT_EQ(r.outcome, MeasurementOutcome::kRejected);
  EXPECT_STREQ(OutcomeName(r.outcome), "nis_gate");
  EXPECT_GT(r.nis, tracker.gate_nis());
  EXPECT_NEAR(tracker.gate_nis(), 16.266, 1e-3);
  ExpectSameBelief(*tracker.posterior(), before, 0.0);
  EXPECT_DOUBLE_EQ(tracker.estimate()->t_s, outlier.t_s);
  // The next good measurement is applied again.
  EXPECT_EQ(tracker.Update(th.ms[41]).outcome, MeasurementOutcome::kApplied);
}

TEST(BallTracker, RestartsAfterTooManyRejectionsInARow) {
  TrackerOptions o;
  o.reacquire_after = 3;
  BallTracker tracker(o);
  const Throw th;
  for (int k = 0; k < 40; ++k) tracker.Update(th.ms[k]);
  // From now on the "ball" is 1 m to the side: something else was tracked.
  std::vector<MeasurementOutcome> outcomes;
  for (int k = 40; k < 43; ++k) {
    BallMeasurement m = th.ms[k];
    m.z[0] += 0.3;
    outcomes.push_back(tracker.Update(m).outcome);
  }
  EXPECT_EQ(outcomes[0], MeasurementOutcome::kRejected);
  EXPECT_EQ(outcomes[1], MeasurementOutcome::kRejected);
  EXPECT_EQ(outcomes[2], MeasurementOutcome::kReinitialised);
  BallMeasurement m = th.ms[42];
  m.z[0] += 0.3;
  const Eigen::Vector3d p_W = m.X_WE * PointFromEyeSpherical<double>(m.z);
  EXPECT_LT((tracker.estimate()->p_W() - p_W).norm(), 1e-9);
}

TEST(BallTracker, InvalidMeasurementsAreRefused) {
  BallTracker tracker{TrackerOptions{}};
  const Throw th;
  tracker.Update(th.ms[0]);
  BallMeasurement m = th.ms[1];
  m.z[1] = std::nan("");
  EXPECT_EQ(tracker.Update(m).outcome, MeasurementOutcome::kInvalid);
  m = th.ms[1];
  m.R(2, 2) = -1.0;
  EXPECT_EQ(tracker.Update(m).outcome, MeasurementOutcome::kInvalid);
  EXPECT_EQ(tracker.Update(th.ms[1]).outcome, MeasurementOutcome::kApplied);
}

// A constant latency: each measurement reaches the tracker latency seconds after its frame, when the
// tracker has already predicted to that later time. It is applied at its own time, so the posteriors
// are the timely tracker's exactly, and the estimate is the posterior predicted to now.
TEST(BallTracker, LateMeasurementsAreAppliedAtTheirOwnTime) {
  const double latency = 0.05;
  BallTracker timely{TrackerOptions{}}, late{TrackerOptions{}};
  const Throw th;
  for (const auto& m : th.ms) {
    timely.Update(m);
    late.PredictTo(m.t_s + latency);
    const UpdateReport r = late.Update(m);
    EXPECT_NEAR(r.lateness_s, latency, 1e-12);
    EXPECT_TRUE(r.used());
    ExpectSameBelief(*late.posterior(), *timely.posterior(), 0.0);
    EXPECT_DOUBLE_EQ(late.estimate()->t_s, m.t_s + latency);
  }
  timely.PredictTo(th.ms.back().t_s + latency);
  ExpectSameBelief(*late.estimate(), *timely.estimate(), 0.0);
}

// Measurements delivered out of order (each pair swapped) are re-sequenced: the result equals the
// in-order run.
TEST(BallTracker, OutOfOrderMeasurementsAreResequenced) {
  BallTracker ordered{TrackerOptions{}}, swapped{TrackerOptions{}};
  const Throw th;
  for (const auto& m : th.ms) ordered.Update(m);
  int resequenced = 0;
  for (std::size_t k = 0; k + 1 < th.ms.size(); k += 2) {
    swapped.Update(th.ms[k + 1]);
    const UpdateReport r = swapped.Update(th.ms[k]);
    EXPECT_TRUE(r.used()) << k;
    EXPECT_EQ(r.resequenced, 1);
    resequenced += r.resequenced;
  }
  if (th.ms.size() % 2) swapped.Update(th.ms.back());
  EXPECT_GT(resequenced, 30);
  ExpectSameBelief(*swapped.posterior(), *ordered.posterior(), 1e-12);
  ExpectSameBelief(*swapped.estimate(), *ordered.estimate(), 1e-12);
}

TEST(BallTracker, MeasurementOlderThanTheHistoryIsTooLate) {
  TrackerOptions o;
  o.history_s = 0.1;
  BallTracker tracker(o);
  const Throw th;
  for (int k = 0; k <= 40; ++k) {
    if (k != 10) tracker.Update(th.ms[k]);
  }
  const BallEstimate before = *tracker.estimate();
  const UpdateReport r = tracker.Update(th.ms[10]);  // 0.1 s, arriving after 0.5 s
  EXPECT_EQ(r.outcome, MeasurementOutcome::kTooLate);
  EXPECT_STREQ(OutcomeName(r.outcome), "too_late");
  ExpectSameBelief(*tracker.estimate(), before, 0.0);
  // Within the history it is still applied.
  BallTracker recent(o);
  for (int k = 0; k <= 40; ++k) {
    if (k != 38) recent.Update(th.ms[k]);
  }
  EXPECT_TRUE(recent.Update(th.ms[38]).used());
}

TEST(BallTracker, OptionsAreChecked) {
  std::string why;
  TrackerOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.gate_probability = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = TrackerOptions{};
  o.gate_probability = 1.0;
  EXPECT_TRUE(o.IsValid(&why));
  EXPECT_TRUE(std::isinf(BallTracker(o).gate_nis()));
}

}  // namespace
}  // namespace eyecatch::estimator
