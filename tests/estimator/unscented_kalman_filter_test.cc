#include "estimator/unscented_kalman_filter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"
#include "estimator/ball_models.h"
#include "estimator/kalman_filter.h"

namespace eyecatch::estimator {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A linear measurement of the position: the UKF must then equal the Kalman filter.
struct PositionMeasurement {
  Eigen::Vector3d operator()(const Vector6d& x) const { return x.head<3>(); }
};

Matrix6d SomeCovariance(std::uint64_t seed) {
  RandomStream rng(seed, StreamPurpose::kTest, {});
  Matrix6d A;
  for (int i = 0; i < 36; ++i) A(i) = rng.Normal();
  return A * A.transpose() + 0.1 * Matrix6d::Identity();
}

class LinearGaussian : public ::testing::TestWithParam<int> {};

TEST_P(LinearGaussian, UkfEqualsTheKalmanFilterOver100Steps) {
  const BallisticProcessModel f{BallisticParams{}};
  UkfOptions options{0.5, 2.0, 1.0};
  options.update_iterations = GetParam();
  UnscentedKalmanFilter<6, 3> ukf(options);
  KalmanFilter<6, 3> kf;
  Vector6d x;
  x << 5, 0.2, 1.4, -3.8, -0.1, 5.6;
  Matrix6d P = Matrix6d::Identity();
  P.bottomRightCorner<3, 3>() *= 9.0;
  ukf.Reset(x, P);
  kf.Reset(x, P);
  RandomStream rng(3, StreamPurpose::kTest, {});
  const Eigen::Matrix3d R = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  Matrix36d H = Matrix36d::Zero();
  H.leftCols<3>().setIdentity();
  for (int k = 0; k < 100; ++k) {
    const double dt = 0.01 + 0.01 * (k % 3);  // variable steps
    const Matrix6d Q = WhiteAccelerationNoise(0.5, dt);
    const LinearTransition tr = GravityTransition(BallisticParams{}.g_W, dt);
    ukf.Predict(f, dt, Q);
    kf.Predict(tr.F, tr.u, Q);
    const Eigen::Vector3d z = kf.x().head<3>() + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.1;
    const auto a = ukf.Update(PositionMeasurement{}, z, R);
    const auto b = kf.Update(H, z, R);
    ASSERT_TRUE(a && b);
    ASSERT_NEAR(a->nis, b->nis, 1e-9) << k;
    ASSERT_LT((ukf.x() - kf.x()).norm(), 1e-9) << k;
    ASSERT_LT((ukf.P() - kf.P()).norm(), 1e-9) << k;
  }
}
INSTANTIATE_TEST_SUITE_P(Iterations, LinearGaussian, ::testing::Values(1, 3));

struct Affine {
  Eigen::Matrix<double, 4, 6> A;
  Eigen::Vector4d b;
  Eigen::Vector4d operator()(const Vector6d& x) const { return A * x + b; }
};

class SigmaPointSettings : public ::testing::TestWithParam<UkfOptions> {};

TEST_P(SigmaPointSettings, UnscentedTransformOfALinearMapIsExact) {
  RandomStream rng(11, StreamPurpose::kTest, {});
  Affine g;
  for (int i = 0; i < 24; ++i) g.A(i) = rng.Normal();
  for (int i = 0; i < 4; ++i) g.b[i] = rng.Normal();
  Vector6d x;
  for (int i = 0; i < 6; ++i) x[i] = rng.Normal();
  const Matrix6d P = SomeCovariance(12);
  UnscentedKalmanFilter<6, 3> ukf(GetParam());
  ukf.Reset(x, P);
  Eigen::Vector4d mean;
  Eigen::Matrix4d cov;
  ukf.Transform<4>(g, &mean, &cov);
  EXPECT_LT((mean - g(x)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((cov - g.A * P * g.A.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(ukf.mean_weights().sum(), 1.0, 1e-14);
}

TEST_P(SigmaPointSettings, PredictThroughALinearModelIsExact) {
  const Matrix6d P = SomeCovariance(13);
  Vector6d x;
  x << 1, 2, 3, -1, 0.5, 4;
  UnscentedKalmanFilter<6, 3> ukf(GetParam());
  ukf.Reset(x, P);
  const double dt = 0.02;
  const Matrix6d Q = WhiteAccelerationNoise(0.3, dt);
  ukf.Predict(BallisticProcessModel{BallisticParams{}}, dt, Q);
  const LinearTransition tr = GravityTransition(BallisticParams{}.g_W, dt);
  EXPECT_LT((ukf.x() - (tr.F * x + tr.u)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ukf.P() - (tr.F * P * tr.F.transpose() + Q)).cwiseAbs().maxCoeff(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Ukf, SigmaPointSettings,
                         ::testing::Values(UkfOptions{1.0, 2.0, 0.0}, UkfOptions{0.5, 2.0, 1.0},
                                           UkfOptions{0.3, 2.0, 3.0}, UkfOptions{1.0, 0.0, -3.0}));

TEST(UnscentedKalmanFilter, WeightsAreVanDerMerwes) {
  UnscentedKalmanFilter<6, 3> ukf(UkfOptions{0.5, 2.0, 1.0});
  const double lambda = 0.25 * 7 - 6;
  EXPECT_DOUBLE_EQ(ukf.mean_weights()[0], lambda / (6 + lambda));
  EXPECT_DOUBLE_EQ(ukf.covariance_weights()[0], lambda / (6 + lambda) + 1 - 0.25 + 2);
  for (int i = 1; i < 13; ++i) EXPECT_DOUBLE_EQ(ukf.mean_weights()[i], 1 / (2 * (6 + lambda)));
}

TEST(UnscentedKalmanFilter, OptionsAreChecked) {
  std::string why;
  EXPECT_TRUE(UkfOptions{}.IsValid(6, &why));
  EXPECT_FALSE((UkfOptions{0.0, 2.0, 0.0}.IsValid(6, &why)));
  EXPECT_FALSE((UkfOptions{1.0, 2.0, -6.0}.IsValid(6, &why)));
  UkfOptions o;
  o.update_iterations = 0;
  EXPECT_FALSE(o.IsValid(6, &why));
  EXPECT_FALSE(why.empty());
}

// An azimuth just below +pi whose sigma points straddle the wrap: the residual and mean hooks keep the
// predicted measurement near pi and the innovation covariance as small as the linearisation says.
TEST(UnscentedKalmanFilter, AngleHooksWrapAcrossPi) {
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  const EyeMeasurementModel h{X_WE.inverse()};
  Vector6d x;
  const double az = kPi - 0.002;
  x << 5 * std::cos(az), 5 * std::sin(az), 0.1, 0, 0, 0;
  Matrix6d P = Matrix6d::Identity() * 1e-4;  // 1 cm: sigma points 2.4 cm = 5 mrad apart in azimuth
  UnscentedKalmanFilter<6, 3> ukf;
  ukf.Reset(x, P);
  const Eigen::Matrix3d R = Eigen::Vector3d(1e-6, 1e-6, 1e-4).asDiagonal();
  const Eigen::Vector3d z(-kPi + 0.001, std::atan2(0.1, 5.0), 5.001);  // 3 mrad past the wrap
  const auto inn = ukf.Update(h, z, R);
  ASSERT_TRUE(inn);
  const Matrix36d H = h.Jacobian(x);
  const Eigen::Matrix3d S_lin = H * P * H.transpose() + R;
  EXPECT_NEAR(inn->residual[0], 0.003, 1e-6);
  EXPECT_LT((inn->S - S_lin).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(inn->nis, 20.0);
  // The estimate moved across the wrap, toward the measurement.
  EXPECT_LT(ukf.x()[1], x[1]);
}

TEST(UnscentedKalmanFilter, GateLeavesTheStateAloneAndReportsTheNis) {
  UnscentedKalmanFilter<6, 3> ukf;
  Vector6d x = Vector6d::Zero();
  ukf.Reset(x, Matrix6d::Identity());
  const auto inn = ukf.Update(PositionMeasurement{}, Eigen::Vector3d(10, 0, 0), Eigen::Matrix3d::Identity(), 16.0);
  ASSERT_TRUE(inn);
  EXPECT_FALSE(inn->applied);
  EXPECT_NEAR(inn->nis, 100.0 / 2.0, 1e-9);  // S = P_pos + R = 2 I
  EXPECT_EQ(ukf.x(), x);
  EXPECT_EQ(ukf.P(), Matrix6d::Identity());
}

TEST(UnscentedKalmanFilter, RepairsALostCovarianceInsteadOfAborting) {
  UnscentedKalmanFilter<6, 3> ukf;
  Matrix6d P = Matrix6d::Identity();
  P(0, 0) = -1e-9;  // not positive definite
  ukf.Reset(Vector6d::Zero(), P);
  ukf.Predict(BallisticProcessModel{BallisticParams{}}, 0.01, Matrix6d::Zero());
  EXPECT_EQ(ukf.repairs(), 1);
  EXPECT_TRUE(ukf.P().allFinite());
  ukf.Reset(Vector6d::Zero(), Matrix6d::Constant(std::nan("")));
  ukf.Predict(BallisticProcessModel{BallisticParams{}}, 0.01, Matrix6d::Zero());
  EXPECT_EQ(ukf.repairs(), 2);
  EXPECT_TRUE(ukf.P().allFinite());
}

// No process noise and measurements at the double precision of the position (1e-12 m at 100 m):
// P collapses towards singular and round-off breaks its positive definiteness now and then over a long
// run. The filter repairs it and neither aborts nor loses the state.
TEST(UnscentedKalmanFilter, LongIllConditionedRunNeverAborts) {
  UnscentedKalmanFilter<6, 3> ukf;
  Vector6d x;
  x << 0, 0, 100, 1, 2, 30;
  Matrix6d P = Matrix6d::Identity();
  P.topLeftCorner<3, 3>() *= 1e6;
  ukf.Reset(x + Vector6d::Constant(0.5), P);
  const BallisticProcessModel f{BallisticParams{}};
  RandomStream rng(21, StreamPurpose::kTest, {});
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() * 1e-24;
  Vector6d truth = x;
  for (int k = 0; k < 20000; ++k) {
    truth = f(truth, 0.001);
    ukf.Predict(f, 0.001, Matrix6d::Zero());
    const Eigen::Vector3d z = truth.head<3>() + 1e-12 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    ukf.Update(PositionMeasurement{}, z, R);
    ASSERT_TRUE(ukf.x().allFinite() && ukf.P().allFinite()) << k;
  }
  EXPECT_GT(ukf.repairs(), 0);  // the repair was needed, and worked
  EXPECT_LT((ukf.x().head<3>() - truth.head<3>()).norm(), 1e-5);
  EXPECT_LT((ukf.x().tail<3>() - truth.tail<3>()).norm(), 1e-2);
}

}  // namespace
}  // namespace eyecatch::estimator
