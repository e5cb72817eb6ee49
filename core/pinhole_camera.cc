#include "core/pinhole_camera.h"

#include <cmath>

#include "core/check.h"
#include "core/float_math.h"

namespace eyecatch {

PinholeCamera::PinholeCamera(int width, int height, double fx, double fy, double cx, double cy)
    : width_(width), height_(height), fx_(fx), fy_(fy), cx_(cx), cy_(cy) {
  EYECATCH_CHECK(width > 0 && height > 0 && fx > 0 && fy > 0, "bad pinhole camera");
}

PinholeCamera PinholeCamera::FromFieldOfView(int width, int height, double fov_rad) {
  const double f = 0.5 * width / std::tan(0.5 * fov_rad);
  return PinholeCamera(width, height, f, f, 0.5 * width - 0.5, 0.5 * height - 0.5);
}

Eigen::Vector3d PinholeCamera::PixelToRay(const Eigen::Vector2d& uv) const {
  const double x_C = (uv.x() - cx_) / fx_, y_C = (uv.y() - cy_) / fy_;
  return Eigen::Vector3d(1.0, -x_C, -y_C).normalized();
}

namespace {
EYECATCH_SIMD_CLONES
void PinholeRays(std::size_t n, const float* __restrict u, const float* __restrict v, float cx, float cy, float inv_fx,
                 float inv_fy, float* __restrict x, float* __restrict y, float* __restrict z) {
  for (std::size_t i = 0; i < n; ++i) {
    const float a = (u[i] - cx) * inv_fx, b = (v[i] - cy) * inv_fy;
    const float inv = 1.0f / std::sqrt(1.0f + a * a + b * b);
    x[i] = inv;
    y[i] = -a * inv;
    z[i] = -b * inv;
  }
}
}  // namespace

void PinholeCamera::PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E,
                                    std::span<float> y_E, std::span<float> z_E) const {
  EYECATCH_CHECK(v.size() == u.size() && x_E.size() >= u.size() && y_E.size() >= u.size() && z_E.size() >= u.size(),
                 "ray batch sizes");
  PinholeRays(u.size(), u.data(), v.data(), static_cast<float>(cx_), static_cast<float>(cy_),
              static_cast<float>(1.0 / fx_), static_cast<float>(1.0 / fy_), x_E.data(), y_E.data(), z_E.data());
}

std::optional<Eigen::Vector2d> PinholeCamera::RayToPixel(const Eigen::Vector3d& dir_E) const {
  if (!(dir_E.x() > 0.0)) return std::nullopt;
  const Eigen::Vector2d uv(cx_ + fx_ * (-dir_E.y() / dir_E.x()), cy_ + fy_ * (-dir_E.z() / dir_E.x()));
  if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > width_ - 0.5 || uv.y() > height_ - 0.5) return std::nullopt;
  return uv;
}

double PinholeCamera::PixelAngularSize(const Eigen::Vector2d& uv) const {
  // At normalised radius rho the tangential size 1 / (f sqrt(1 + rho^2)) exceeds the radial one
  // 1 / (f (1 + rho^2)).
  const double x = (uv.x() - cx_) / fx_, y = (uv.y() - cy_) / fy_;
  return 1.0 / (std::sqrt(fx_ * fy_) * std::sqrt(1.0 + x * x + y * y));
}

double PinholeCamera::HalfFieldOfView() const { return std::atan2(0.5 * width_, fx_); }

CameraDescription PinholeCamera::Describe() const {
  return {CameraKind::kPinhole,
          {{"width", width_}, {"height", height_}, {"fx", fx_}, {"fy", fy_}, {"cx", cx_}, {"cy", cy_}}};
}

}  // namespace eyecatch
