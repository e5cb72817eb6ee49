#include "core/fisheye_camera.h"

#include <cmath>

#include "core/check.h"
#include "core/float_math.h"
#include "core/units.h"

namespace eyecatch {

FisheyeCamera::FisheyeCamera(int width, int height, double fx, double fy, double cx, double cy)
    : width_(width), height_(height), fx_(fx), fy_(fy), cx_(cx), cy_(cy) {
  EYECATCH_CHECK(width > 0 && height > 0 && fx > 0 && fy > 0, "bad fisheye camera");
}

FisheyeCamera FisheyeCamera::FromFieldOfView(int width, int height, double fov_rad) {
  const double f = 0.5 * width / (0.5 * fov_rad);
  return FisheyeCamera(width, height, f, f, 0.5 * width - 0.5, 0.5 * height - 0.5);
}

double FisheyeCamera::Theta(const Eigen::Vector2d& uv) const {
  return std::hypot((uv.x() - cx_) / fx_, (uv.y() - cy_) / fy_);
}

Eigen::Vector3d FisheyeCamera::PixelToRay(const Eigen::Vector2d& uv) const {
  const double a = (uv.x() - cx_) / fx_, b = (uv.y() - cy_) / fy_;
  const double theta = std::hypot(a, b);
  if (theta == 0.0) return Eigen::Vector3d::UnitX();
  const double s = std::sin(theta) / theta;
  return {std::cos(theta), -s * a, -s * b};
}

std::optional<Eigen::Vector2d> FisheyeCamera::RayToPixel(const Eigen::Vector3d& dir_E) const {
  const double s = std::hypot(dir_E.y(), dir_E.z());
  if (s == 0.0 && dir_E.x() <= 0.0) return std::nullopt;  // zero vector or straight behind
  Eigen::Vector2d uv(cx_, cy_);
  if (s > 0.0) {
    const double theta = std::atan2(s, dir_E.x());
    uv += Eigen::Vector2d(fx_ * theta * (-dir_E.y() / s), fy_ * theta * (-dir_E.z() / s));
  }
  if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > width_ - 0.5 || uv.y() > height_ - 0.5) return std::nullopt;
  return uv;
}

bool FisheyeCamera::IsValidPixel(const Eigen::Vector2d& uv) const { return Theta(uv) < kPi; }

bool FisheyeCamera::AllPixelsValid() const {
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(width_ - 1.0, 0),
                                       Eigen::Vector2d(0, height_ - 1.0), Eigen::Vector2d(width_ - 1.0, height_ - 1.0)}) {
    if (!IsValidPixel(corner)) return false;
  }
  return true;
}

double FisheyeCamera::PixelAngularSize(const Eigen::Vector2d& uv) const {
  // Radially 1/f; tangentially sin(theta) / (theta f), never larger. With fx != fy, the larger 1/f.
  return 1.0 / std::min(fx_, fy_);
}

double FisheyeCamera::HalfFieldOfView() const { return (0.5 * width_) / fx_; }

CameraDescription FisheyeCamera::Describe() const {
  return {CameraKind::kFisheye,
          {{"width", width_}, {"height", height_}, {"fx", fx_}, {"fy", fy_}, {"cx", cx_}, {"cy", cy_}}};
}

namespace {
EYECATCH_SIMD_CLONES
void FisheyeRays(std::size_t n, const float* __restrict u, const float* __restrict v, float cx, float cy, float inv_fx,
                 float inv_fy, float* __restrict x, float* __restrict y, float* __restrict z) {
  for (std::size_t i = 0; i < n; ++i) {
    const float a = (u[i] - cx) * inv_fx, b = (v[i] - cy) * inv_fy;
    const float theta = std::sqrt(a * a + b * b);
    float s, c;
    fmath::SinCos(theta, &s, &c);
    const float scale = fmath::Select(theta > 0.0f, s / theta, 1.0f);
    x[i] = c;
    y[i] = -scale * a;
    z[i] = -scale * b;
  }
}
}  // namespace

void FisheyeCamera::PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E,
                                    std::span<float> y_E, std::span<float> z_E) const {
  EYECATCH_CHECK(v.size() == u.size() && x_E.size() >= u.size() && y_E.size() >= u.size() && z_E.size() >= u.size(),
                 "ray batch sizes");
  FisheyeRays(u.size(), u.data(), v.data(), static_cast<float>(cx_), static_cast<float>(cy_),
              static_cast<float>(1.0 / fx_), static_cast<float>(1.0 / fy_), x_E.data(), y_E.data(), z_E.data());
}

}  // namespace eyecatch
