// The gate: the prediction projected through the camera, its covariance by the Jacobian (against
// Monte Carlo), the ball's size in pixels.

#include "perception/gate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::perception {
namespace {

TEST(Gate, ProjectsThePredictionWithItsCovariance) {
  const auto fov = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const auto pin = PinholeCamera::FromFieldOfView(200, 160, DegToRad(60));
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();
  X_WE.translation() = Eigen::Vector3d(0.1, 0.0, 1.6);
  X_WE.linear() = RotationFromAzEl(0.2, -0.1);
  for (const CameraModel* camera : {static_cast<const CameraModel*>(&fov), static_cast<const CameraModel*>(&pin)}) {
    BallEstimate e;
    e.x << X_WE * Eigen::Vector3d(3.0, 0.4, -0.2), Eigen::Vector3d(-3, 0, 2);
    Eigen::Matrix3d A;
    A << 0.03, 0.01, 0.0, 0.0, 0.02, 0.005, 0.004, 0.0, 0.04;
    e.P.setIdentity();
    e.P.topLeftCorner<3, 3>() = A * A.transpose();
    const auto gate = PredictGate(e, X_WE, *camera, 0.035);
    ASSERT_TRUE(gate);
    EXPECT_TRUE(gate->uv.isApprox(*camera->RayToPixel(X_WE.inverse() * e.p_W()), 1e-12));
    // Monte Carlo: positions drawn from the estimate, projected.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    const int n = 4000;
    std::vector<Eigen::Vector2d> uv(n);
    for (int i = 0; i < n; ++i) {
      RandomStream rng(3, StreamPurpose::kTest, {static_cast<std::uint64_t>(i)});
      const Eigen::Vector3d z(rng.Normal(), rng.Normal(), rng.Normal());
      uv[i] = *camera->RayToPixel(X_WE.inverse() * (e.p_W() + A * z));
      mean += uv[i] / n;
    }
    for (const auto& u : uv) cov += (u - mean) * (u - mean).transpose() / (n - 1);
    // The gate adds a (2 px)^2 floor for the centroid's own error.
    const Eigen::Matrix2d predicted = gate->cov_px - 4.0 * Eigen::Matrix2d::Identity();
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(cov(i, i) / predicted(i, i), 1.0, 0.1) << i;
    // A point on the predicted centre is at distance 0; one sigma along x is at distance 1.
    EXPECT_DOUBLE_EQ(gate->Distance2(gate->uv), 0.0);
    const Eigen::Vector2d one(std::sqrt(gate->cov_px(0, 0)), 0.0);
    const double d2 = gate->Distance2(gate->uv + one);
    EXPECT_GT(d2, 0.9);  // >= 1 with correlation
    // The ball's radius in pixels: its angular radius over the smallest pixel step there.
    const double rho = std::asin(0.035 / (X_WE.inverse() * e.p_W()).norm());
    EXPECT_GT(gate->radius_px, 0.9 * rho / camera->PixelAngularSize(gate->uv));
  }
}

TEST(Gate, NoneWhenThePredictionLeavesTheImage) {
  const auto pin = PinholeCamera::FromFieldOfView(200, 160, DegToRad(60));
  BallEstimate behind;
  behind.x << -3, 0, 1.6, 0, 0, 0;
  EXPECT_FALSE(PredictGate(behind, Eigen::Isometry3d::Identity(), pin, 0.035));
}

}  // namespace
}  // namespace eyecatch::perception
