#include <gtest/gtest.h>

#include "core/random.h"
#include "estimator/ball_models.h"
#include "estimator/unscented_kalman_filter.h"

namespace eyecatch::estimator {
namespace {

// A linear measurement of the position: the UKF must then equal the Kalman filter.
struct PositionMeasurement {
  Eigen::Vector3d operator()(const Vector6d& x) const { return x.head<3>(); }
  Eigen::Vector3d Residual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const { return a - b; }
};

TEST(UnscentedKalmanFilter, EqualsTheKalmanFilterOnALinearGaussianModel) {
  const BallisticProcessModel f{BallisticParams{}};
  UnscentedKalmanFilter<6, 3> ukf(UkfOptions{0.5, 2.0, 1.0});
  Vector6d x;
  x << 5, 0.2, 1.4, -3.8, -0.1, 5.6;
  Matrix6d P = Matrix6d::Identity();
  P.bottomRightCorner<3, 3>() *= 9.0;
  ukf.Reset(x, P);
  Vector6d x_kf = x;
  Matrix6d P_kf = P;
  RandomStream rng(3, StreamPurpose::kTest, {});
  const Eigen::Matrix3d R = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  Matrix6d F = Matrix6d::Identity();
  const double dt = 0.01;
  F.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 6, 1> u;  // gravity as a known input
  u << 0, 0, -0.5 * 9.81 * dt * dt, 0, 0, -9.81 * dt;
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  for (int k = 0; k < 100; ++k) {
    const Matrix6d Q = WhiteAccelerationNoise(0.5, dt);
    ukf.Predict(f, dt, Q);
    x_kf = F * x_kf + u;
    P_kf = F * P_kf * F.transpose() + Q;
    const Eigen::Vector3d z = x_kf.head<3>() + Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 0.1;
    ukf.Update(PositionMeasurement{}, z, R);
    const Eigen::Matrix3d S = H * P_kf * H.transpose() + R;
    const Eigen::Matrix<double, 6, 3> K = P_kf * H.transpose() * S.inverse();
    x_kf += K * (z - H * x_kf);
    P_kf = (Matrix6d::Identity() - K * H) * P_kf;
    ASSERT_LT((ukf.x() - x_kf).norm(), 1e-9) << k;
    ASSERT_LT((ukf.P() - P_kf).norm(), 1e-9) << k;
  }
}

TEST(UnscentedKalmanFilter, RepairsALostCovarianceInsteadOfAborting) {
  UnscentedKalmanFilter<6, 3> ukf;
  Matrix6d P = Matrix6d::Identity();
  P(0, 0) = -1e-9;  // not positive definite
  ukf.Reset(Vector6d::Zero(), P);
  ukf.Predict(BallisticProcessModel{BallisticParams{}}, 0.01, Matrix6d::Zero());
  EXPECT_EQ(ukf.repairs(), 1);
  EXPECT_TRUE(ukf.P().allFinite());
}

}  // namespace
}  // namespace eyecatch::estimator
