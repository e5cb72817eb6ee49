#include "perception/gate.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace eyecatch::perception {

double Gate::Distance2(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d r = uv_px - uv;
  return r.dot(cov_px.inverse() * r);
}

std::optional<Gate> PredictGate(const BallEstimate& estimate, const Eigen::Isometry3d& X_WE, const CameraModel& camera,
                                double ball_radius_m) {
  const Eigen::Isometry3d X_EW = X_WE.inverse();
  const Eigen::Vector3d p_E = X_EW * estimate.p_W();
  const auto uv = camera.RayToPixel(p_E);
  if (!uv) return std::nullopt;
  // Jacobian of the projection by central differences (1 mm steps).
  Eigen::Matrix<double, 2, 3> J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    dp[k] = 1e-3;
    const auto a = camera.RayToPixel(X_EW * (estimate.p_W() + dp));
    const auto b = camera.RayToPixel(X_EW * (estimate.p_W() - dp));
    if (!a || !b) return std::nullopt;
    J.col(k) = (*a - *b) / 2e-3;
  }
  Gate g;
  g.uv = *uv;
  g.cov_px = J * estimate.P_pos() * J.transpose() + Eigen::Matrix2d::Identity() * 4.0;
  // The ball's largest extent in pixels: its angular radius over the smallest angular size of a pixel
  // step there (the smallest singular value of the ray's Jacobian in the pixel coordinates).
  const double range = p_E.norm();
  if (range > ball_radius_m) {
    Eigen::Matrix<double, 3, 2> M;
    M.col(0) = camera.PixelToRay(*uv + Eigen::Vector2d(0.5, 0)) - camera.PixelToRay(*uv - Eigen::Vector2d(0.5, 0));
    M.col(1) = camera.PixelToRay(*uv + Eigen::Vector2d(0, 0.5)) - camera.PixelToRay(*uv - Eigen::Vector2d(0, 0.5));
    const Eigen::Matrix2d G = M.transpose() * M;
    const double half_trace = 0.5 * G.trace(), det = G.determinant();
    const double smallest = std::sqrt(std::max(1e-30, half_trace - std::sqrt(std::max(0.0, half_trace * half_trace - det))));
    g.radius_px = std::asin(ball_radius_m / range) / smallest;
  }
  return g;
}

}  // namespace eyecatch::perception
