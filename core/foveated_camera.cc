#include "core/foveated_camera.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/float_math.h"
#include "core/units.h"

namespace eyecatch {

FoveatedCamera::FoveatedCamera(int width, int height, double mar0_rad, double e2_rad)
    : width_(width), height_(height), mar0_(mar0_rad), e2_(e2_rad),
      cu_(0.5 * width - 0.5), cv_(0.5 * height - 0.5), k_(mar0_rad / e2_rad) {
  EYECATCH_CHECK(width > 0 && height > 0 && mar0_rad > 0 && e2_rad > 0, "bad foveated camera");
}

FoveatedCamera FoveatedCamera::FromFieldOfView(int width, int height, double fov_rad, double e2_rad) {
  // e(W/2) = fov/2  =>  k = log(1 + fov / (2 E2)) / (W/2).
  const double k = std::log1p(0.5 * fov_rad / e2_rad) / (0.5 * width);
  return FoveatedCamera(width, height, k * e2_rad, e2_rad);
}

int FoveatedCamera::SizeForFieldOfView(double fov_rad, double mar0_rad, double e2_rad) {
  const double half = (e2_rad / mar0_rad) * std::log1p(0.5 * fov_rad / e2_rad);
  return 2 * static_cast<int>(std::ceil(half - 1e-9));
}

double FoveatedCamera::EccentricityAtRadius(double r_px) const { return e2_ * std::expm1(k_ * r_px); }
double FoveatedCamera::RadiusAtEccentricity(double e_rad) const { return std::log1p(e_rad / e2_) / k_; }

Eigen::Vector3d FoveatedCamera::PixelToRay(const Eigen::Vector2d& uv) const {
  const double du = uv.x() - cu_, dv = uv.y() - cv_;
  const double r = std::hypot(du, dv);
  if (r == 0.0) return Eigen::Vector3d::UnitX();
  const double e = EccentricityAtRadius(r);
  const double s = std::sin(e) / r;
  return {std::cos(e), -s * du, -s * dv};
}

void FoveatedCamera::PixelsToRays(std::span<const Eigen::Vector2d> uv, std::span<Eigen::Vector3d> dir_E) const {
  for (std::size_t i = 0; i < uv.size(); ++i) dir_E[i] = FoveatedCamera::PixelToRay(uv[i]);
}

namespace {
EYECATCH_SIMD_CLONES
void FoveatedRays(std::size_t n, const float* __restrict u, const float* __restrict v, float cu, float cv, float k,
                  float e2, float mar0, float* __restrict x, float* __restrict y, float* __restrict z) {
  for (std::size_t i = 0; i < n; ++i) {
    const float du = u[i] - cu, dv = v[i] - cv;
    const float r = std::sqrt(du * du + dv * dv);
    // e2 (exp(k r) - 1): exp's absolute error (not expm1's relative one) is what a direction needs.
    const float e = e2 * (fmath::Exp(k * r) - 1.0f);
    float s, c;
    fmath::SinCos(e, &s, &c);
    const float scale = fmath::Select(r > 0.0f, s / r, mar0);  // sin(e) / r -> MAR0 at the centre
    x[i] = c;
    y[i] = -scale * du;
    z[i] = -scale * dv;
  }
}
}  // namespace

void FoveatedCamera::PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E,
                                     std::span<float> y_E, std::span<float> z_E) const {
  EYECATCH_CHECK(v.size() == u.size() && x_E.size() >= u.size() && y_E.size() >= u.size() && z_E.size() >= u.size(),
                 "ray batch sizes");
  FoveatedRays(u.size(), u.data(), v.data(), static_cast<float>(cu_), static_cast<float>(cv_), static_cast<float>(k_),
               static_cast<float>(e2_), static_cast<float>(mar0_), x_E.data(), y_E.data(), z_E.data());
}

namespace {
EYECATCH_SIMD_CLONES
void PixelTerms(int n, const float* __restrict cu, const float* __restrict cv, float ccu, float ccv, float k, float e2,
                float* __restrict r0, float* __restrict big_e0, float* __restrict s0, float* __restrict c0) {
  for (int i = 0; i < n; ++i) {
    const float du = cu[i] - ccu, dv = cv[i] - ccv;
    const float r = std::sqrt(du * du + dv * dv);
    const float big_e = e2 * fmath::Exp(k * r);
    float s, c;
    fmath::SinCos(big_e - e2, &s, &c);
    r0[i] = r, big_e0[i] = big_e, s0[i] = s, c0[i] = c;
  }
}

EYECATCH_SIMD_CLONES
void SampleRays(int n, int samples, const float* __restrict cu, const float* __restrict cv, const float* __restrict ju,
                const float* __restrict jv, float ccu, float ccv, float k, float mar0, const float* __restrict r0,
                const float* __restrict big_e0, const float* __restrict s0, const float* __restrict c0,
                float* __restrict x, float* __restrict y, float* __restrict z) {
  for (int j = 0; j < samples; ++j) {
    for (int i = 0; i < n; ++i) {
      const int o = j * n + i;
      const float du = cu[i] - 0.5f + ju[o] - ccu, dv = cv[i] - 0.5f + jv[o] - ccv;
      const float r = std::sqrt(du * du + dv * dv);
      // exp(t) - 1 and the sine and cosine of the step d, both small (see kMaxStep).
      const float t = k * (r - r0[i]);
      const float em1 = t * (1.0f + t * (0.5f + t * (1.0f / 6 + t * (1.0f / 24 + t * (1.0f / 120)))));
      const float d = big_e0[i] * em1, d2 = d * d;
      const float sd = d * (1.0f - d2 * (1.0f / 6 - d2 * (1.0f / 120 - d2 * (1.0f / 5040))));
      const float cd = 1.0f - d2 * (0.5f - d2 * (1.0f / 24 - d2 * (1.0f / 720)));
      const float se = s0[i] * cd + c0[i] * sd, ce = c0[i] * cd - s0[i] * sd;
      const float scale = fmath::Select(r > 0.0f, se / r, mar0);
      x[o] = ce;
      y[o] = -scale * du;
      z[o] = -scale * dv;
    }
  }
}
}  // namespace

void FoveatedCamera::PixelSamplesToRaysSoA(int n, int samples, const float* cu, const float* cv, const float* ju,
                                           const float* jv, float* x_E, float* y_E, float* z_E) const {
  // The series are exact to float while |k (r - r0)| <= 0.75 k <= 0.1 and the step in eccentricity
  // within a pixel, at most 0.75 MAR at the image's far corner, stays below 0.15 rad.
  if (!(0.75 * k_ <= 0.1 && 0.75 * PixelAngularSize({-0.5, -0.5}) <= 0.15)) {
    CameraModel::PixelSamplesToRaysSoA(n, samples, cu, cv, ju, jv, x_E, y_E, z_E);
    return;
  }
  constexpr int kChunk = 256;
  alignas(64) float r0[kChunk], big_e0[kChunk], s0[kChunk], c0[kChunk];
  const auto ccu = static_cast<float>(cu_), ccv = static_cast<float>(cv_), k = static_cast<float>(k_);
  for (int i0 = 0; i0 < n; i0 += kChunk) {
    const int m = std::min(kChunk, n - i0);
    PixelTerms(m, cu + i0, cv + i0, ccu, ccv, k, static_cast<float>(e2_), r0, big_e0, s0, c0);
    if (m == n) {
      SampleRays(n, samples, cu, cv, ju, jv, ccu, ccv, k, static_cast<float>(mar0_), r0, big_e0, s0, c0, x_E, y_E, z_E);
    } else {
      for (int j = 0; j < samples; ++j) {
        const int o = j * n + i0;
        SampleRays(m, 1, cu + i0, cv + i0, ju + o, jv + o, ccu, ccv, k, static_cast<float>(mar0_), r0, big_e0, s0, c0,
                   x_E + o, y_E + o, z_E + o);
      }
    }
  }
}

bool FoveatedCamera::AllPixelsValid() const {
  // The corner pixel centres are the furthest from the centre.
  return IsValidPixel({0.0, 0.0}) && IsValidPixel({width_ - 1.0, height_ - 1.0});
}

std::optional<Eigen::Vector2d> FoveatedCamera::RayToPixel(const Eigen::Vector3d& dir_E) const {
  const double s = std::hypot(dir_E.y(), dir_E.z());
  if (s == 0.0 && dir_E.x() <= 0.0) return std::nullopt;  // zero vector or straight behind
  Eigen::Vector2d uv(cu_, cv_);
  if (s > 0.0) {
    const double e = std::atan2(s, dir_E.x());
    const double r = RadiusAtEccentricity(e);
    uv += Eigen::Vector2d(-dir_E.y() / s * r, -dir_E.z() / s * r);
  }
  if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > width_ - 0.5 || uv.y() > height_ - 0.5) return std::nullopt;
  return uv;
}

bool FoveatedCamera::IsValidPixel(const Eigen::Vector2d& uv) const {
  return EccentricityAtRadius(std::hypot(uv.x() - cu_, uv.y() - cv_)) < kPi;
}

double FoveatedCamera::PixelAngularSize(const Eigen::Vector2d& uv) const {
  return mar0_ * std::exp(k_ * std::hypot(uv.x() - cu_, uv.y() - cv_));
}

CameraDescription FoveatedCamera::Describe() const {
  return {CameraKind::kFoveated,
          {{"width", width_}, {"height", height_}, {"mar0_rad", mar0_}, {"e2_rad", e2_}}};
}

}  // namespace eyecatch
