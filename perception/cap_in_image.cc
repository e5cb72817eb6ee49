// How much of a cap the image holds (ball_detector.h, steps 4 and 6): whether it lies wholly on valid
// pixels, and else the part of it inside, from the coverage it predicts on the image's pixels.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/units.h"
#include "perception/cap_fit.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

using internal::PixelGeometry;

namespace {

// cos and sin of 2 pi k / 32, k = 0..31 (the cap's edge is probed at these angles).
const std::array<std::array<double, 2>, 32> kCircle32 = [] {
  std::array<std::array<double, 2>, 32> t{};
  for (int k = 0; k < 32; ++k) {
    const double phi = 2.0 * kPi * k / 32;
    t[k] = {std::cos(phi), std::sin(phi)};
  }
  return t;
}();

}  // namespace

bool BallDetector::Impl::CapInsideImage(const Eigen::Vector3d& axis, double rho, double pixel) const {
  const double r = std::min(0.5 * kPi, rho + 1.5 * pixel);
  // Wholly inside the cone the image holds, so are the probes (each within r of the axis).
  if (std::acos(std::clamp(axis.x(), -1.0, 1.0)) + r < inscribed_rad_) return true;
  Eigen::Vector3d t1, t2;
  AzElTangents(axis, &t1, &t2);
  const double cos_r = std::cos(r), sin_r = std::sin(r);
  for (int k = 0; k < 32; ++k) {
    const auto uv = camera_.RayToPixel(cos_r * axis + sin_r * (kCircle32[k][0] * t1 + kCircle32[k][1] * t2));
    if (!uv || !camera_.IsValidPixel(*uv)) return false;
  }
  return true;
}

double BallDetector::Impl::PredictedInImage(const Eigen::Vector3d& axis, double rho) const {
  // The cap's bounding box in the image, from points just outside its edge.
  double u0 = W_, v0 = H_, u1 = -1, v1 = -1;
  Eigen::Vector3d t1, t2;
  AzElTangents(axis, &t1, &t2);
  bool off_image = false;
  const auto centre = camera_.RayToPixel(axis);
  const double margin = 2.0 * (centre ? camera_.PixelAngularSize(*centre) : 0.01);
  const double r = std::min(0.5 * kPi, rho + margin), cos_r = std::cos(r), sin_r = std::sin(r);
  for (int k = 0; k < 32; ++k) {
    const Eigen::Vector3d d = cos_r * axis + sin_r * (kCircle32[k][0] * t1 + kCircle32[k][1] * t2);
    const auto uv = camera_.RayToPixel(d);
    if (!uv) {
      off_image = true;
      continue;
    }
    u0 = std::min(u0, uv->x()), v0 = std::min(v0, uv->y()), u1 = std::max(u1, uv->x()), v1 = std::max(v1, uv->y());
  }
  if (centre) {
    u0 = std::min(u0, centre->x()), v0 = std::min(v0, centre->y());
    u1 = std::max(u1, centre->x()), v1 = std::max(v1, centre->y());
  }
  // Cut by the border: the box runs to the image edge on the side(s) where points fell off.
  if (off_image) {
    if (u1 < 0) return 0.0;
    u0 = std::min(u0, 0.0), v0 = std::min(v0, 0.0), u1 = std::max(u1, W_ - 1.0), v1 = std::max(v1, H_ - 1.0);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u0)) - 1), y0 = std::max(0, static_cast<int>(std::floor(v0)) - 1);
  const int x1 = std::min(W_ - 1, static_cast<int>(std::ceil(u1)) + 1), y1 = std::min(H_ - 1, static_cast<int>(std::ceil(v1)) + 1);
  const Eigen::Vector3f a = axis.cast<float>();
  double sum = 0.0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const PixelGeometry& p = At(x, y);
      if (p.solid_angle == 0.0f) continue;
      const double phi = std::acos(std::clamp(static_cast<double>(a.dot(p.ray)), -1.0, 1.0));
      if (phi < rho - 2.0 * p.size) {
        sum += p.solid_angle;
      } else if (phi < rho + 2.0 * p.size) {
        CoverageSample s{p.ray, p.d_du, p.d_dv, p.solid_angle, 0.0f, false};
        sum += CapCoverage(s, axis, rho) * p.solid_angle;
      }
    }
  }
  return sum;
}

}  // namespace eyecatch::perception
