#include "estimator/kalman_filter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"

namespace eyecatch::estimator {
namespace {

using Kf1 = KalmanFilter<1, 1>;

// A constant x measured n times with variance r from a prior (m0, p0): the posterior is
// p = 1 / (1/p0 + n/r), m = p (m0/p0 + sum z / r).
TEST(KalmanFilter, ConstantFromRepeatedMeasurementsIsTheClosedForm) {
  const double m0 = 2.0, p0 = 4.0, r = 0.25;
  Kf1 kf;
  kf.Reset(Kf1::State(m0), Kf1::StateCov(p0));
  RandomStream rng(1, StreamPurpose::kTest, {});
  double sum = 0;
  for (int n = 1; n <= 50; ++n) {
    kf.Predict(Kf1::StateCov::Identity(), Kf1::State::Zero(), Kf1::StateCov::Zero());
    const double z = 3.0 + 0.5 * rng.Normal();
    sum += z;
    ASSERT_TRUE(kf.Update(Kf1::MeasurementMatrix::Identity(), Kf1::Measurement(z), Kf1::MeasurementCov(r)));
    const double p = 1.0 / (1.0 / p0 + n / r);
    EXPECT_NEAR(kf.P()(0), p, 1e-14);
    EXPECT_NEAR(kf.x()(0), p * (m0 / p0 + sum / r), 1e-12);
  }
}

TEST(KalmanFilter, GateLeavesTheStateAloneAndReportsTheNis) {
  Kf1 kf;
  kf.Reset(Kf1::State(0.0), Kf1::StateCov(1.0));
  const auto inn = kf.Update(Kf1::MeasurementMatrix::Identity(), Kf1::Measurement(6.0), Kf1::MeasurementCov(1.0), 9.0);
  ASSERT_TRUE(inn);
  EXPECT_FALSE(inn->applied);
  EXPECT_DOUBLE_EQ(inn->nis, 36.0 / 2.0);
  EXPECT_EQ(kf.x()(0), 0.0);
  EXPECT_EQ(kf.P()(0), 1.0);
}

TEST(KalmanFilter, InnovationCovarianceThatIsNotPositiveDefiniteSkipsTheUpdate) {
  Kf1 kf;
  kf.Reset(Kf1::State(0.0), Kf1::StateCov(0.0));
  EXPECT_FALSE(kf.Update(Kf1::MeasurementMatrix::Identity(), Kf1::Measurement(1.0), Kf1::MeasurementCov(-1.0)));
  EXPECT_EQ(kf.x()(0), 0.0);
}

}  // namespace
}  // namespace eyecatch::estimator
