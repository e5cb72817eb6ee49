#include "estimator/extended_kalman_filter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"
#include "estimator/ball_models.h"
#include "estimator/kalman_filter.h"

namespace eyecatch::estimator {
namespace {

struct LinearPosition {
  Eigen::Vector3d operator()(const Vector6d& x) const { return x.head<3>(); }
  Matrix36d Jacobian(const Vector6d&) const {
    Matrix36d H = Matrix36d::Zero();
    H.leftCols<3>().setIdentity();
    return H;
  }
};

TEST(ExtendedKalmanFilter, EqualsTheKalmanFilterOnALinearGaussianModel) {
  const BallisticProcessModel f{BallisticParams{}};
  ExtendedKalmanFilter<6, 3> ekf(2);
  KalmanFilter<6, 3> kf;
  Vector6d x;
  x << 5, 0.2, 1.4, -3.8, -0.1, 5.6;
  const Matrix6d P = Matrix6d::Identity() * 2.0;
  ekf.Reset(x, P);
  kf.Reset(x, P);
  RandomStream rng(4, StreamPurpose::kTest, {});
  const Eigen::Matrix3d R = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  for (int k = 0; k < 100; ++k) {
    const double dt = 0.02;
    const LinearTransition tr = GravityTransition(BallisticParams{}.g_W, dt);
    ekf.Predict(f, dt, WhiteAccelerationNoise(0.5, dt));
    kf.Predict(tr.F, tr.u, WhiteAccelerationNoise(0.5, dt));
    const Eigen::Vector3d z = kf.x().head<3>() + 0.1 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
    ekf.Update(LinearPosition{}, z, R);
    kf.Update(LinearPosition{}.Jacobian(x), z, R);
    ASSERT_LT((ekf.x() - kf.x()).norm(), 1e-9) << k;
    ASSERT_LT((ekf.P() - kf.P()).norm(), 1e-9) << k;
  }
}

// A range-only measurement of a 2-D point: with iterations the update is Gauss-Newton on the MAP
// objective J(x) = |x - m|^2_P^-1 + (z - |x|)^2 / r, so its gradient vanishes at the result.
struct Range2 {
  template <typename T>
  Eigen::Matrix<T, 1, 1> operator()(const Eigen::Matrix<T, 2, 1>& x) const {
    return Eigen::Matrix<T, 1, 1>(x.norm());
  }
  Eigen::Matrix<double, 1, 2> Jacobian(const Eigen::Vector2d& x) const { return x.normalized().transpose(); }
};

TEST(ExtendedKalmanFilter, IteratedUpdateReachesTheMapEstimate) {
  const Eigen::Vector2d m(1.0, 0.5);
  const Eigen::Matrix2d P = Eigen::Vector2d(0.3, 0.2).asDiagonal();
  const double z = 2.0, r = 0.01;
  ExtendedKalmanFilter<2, 1> ekf(30);
  ekf.Reset(m, P);
  ASSERT_TRUE(ekf.Update(Range2{}, Eigen::Matrix<double, 1, 1>(z), Eigen::Matrix<double, 1, 1>(r)));
  const Eigen::Vector2d x = ekf.x();
  const Eigen::Vector2d grad = P.inverse() * (x - m) - Range2{}.Jacobian(x).transpose() * (z - x.norm()) / r;
  EXPECT_LT(grad.norm(), 1e-8);
  // One linearisation stops short of it.
  ExtendedKalmanFilter<2, 1> once(1);
  once.Reset(m, P);
  once.Update(Range2{}, Eigen::Matrix<double, 1, 1>(z), Eigen::Matrix<double, 1, 1>(r));
  const Eigen::Vector2d g1 = P.inverse() * (once.x() - m) - Range2{}.Jacobian(once.x()).transpose() * (z - once.x().norm()) / r;
  EXPECT_GT(g1.norm(), 1e-3);
}

}  // namespace
}  // namespace eyecatch::estimator
