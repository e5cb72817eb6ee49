#include <cmath>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/random.h"
#include "estimator/ball_tracker.h"

namespace eyecatch::estimator {
namespace {

// Measurements of a ballistic flight seen from a fixed eye with noise of the stated covariance.
struct Flight {
  Eigen::Vector3d p0{5, 0.2, 1.4}, v0{-3.8, -0.15, 5.6};
  Eigen::Vector3d At(double t) const { return p0 + v0 * t + 0.5 * Eigen::Vector3d(0, 0, -9.81) * t * t; }
};

BallMeasurement Measure(const Flight& f, double t, RandomStream& rng, const Eigen::Isometry3d& X_WE) {
  BallMeasurement m;
  m.t_s = t;
  m.X_WE = X_WE;
  const Eigen::Vector3d sigma(0.002, 0.002, 0.05);
  m.R = sigma.cwiseAbs2().asDiagonal();
  m.z = EyeSphericalFromPoint<double>(Eigen::Vector3d(X_WE.inverse() * f.At(t)));
  for (int k = 0; k < 3; ++k) m.z[k] += sigma[k] * rng.Normal();
  return m;
}

TEST(BallTracker, InitialisesFromTheFirstMeasurementAndConverges) {
  BallTracker tracker{TrackerOptions{}};
  EXPECT_FALSE(tracker.estimate().has_value());
  const Flight flight;
  RandomStream rng(5, StreamPurpose::kTest, {});
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  X_WE.translation() = Eigen::Vector3d(0.08, 0, 1.58);
  const auto first = tracker.Update(Measure(flight, 0.0, rng, X_WE));
  EXPECT_TRUE(first.initialised);
  ASSERT_TRUE(tracker.estimate());
  EXPECT_LT((tracker.estimate()->p_W() - flight.p0).norm(), 0.3);
  for (int k = 1; k <= 80; ++k) tracker.Update(Measure(flight, 0.01 * k, rng, X_WE));
  const BallEstimate& e = *tracker.estimate();
  EXPECT_LT((e.p_W() - flight.At(0.8)).norm(), 0.05);
  EXPECT_LT((e.v_W() - (flight.v0 + Eigen::Vector3d(0, 0, -9.81 * 0.8))).norm(), 0.3);
}

TEST(BallTracker, WithoutMeasurementsItOnlyPredictsAndGrowsUncertain) {
  BallTracker tracker{TrackerOptions{}};
  const Flight flight;
  RandomStream rng(6, StreamPurpose::kTest, {});
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  X_WE.translation() = Eigen::Vector3d(0.08, 0, 1.58);
  for (int k = 0; k <= 30; ++k) tracker.Update(Measure(flight, 0.01 * k, rng, X_WE));
  double sigma = tracker.estimate()->PositionSigma();
  for (int k = 31; k <= 60; ++k) {
    tracker.PredictTo(0.01 * k);
    const double s = tracker.estimate()->PositionSigma();
    EXPECT_GT(s, sigma);
    sigma = s;
  }
  EXPECT_DOUBLE_EQ(tracker.estimate()->t_s, 0.6);
}

}  // namespace
}  // namespace eyecatch::estimator
