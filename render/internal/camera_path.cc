#include "render/internal/camera_path.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/float_math.h"

namespace eyecatch::render::internal {
namespace {

// Below this slerp angle the weights are linear (the difference is under float resolution).
constexpr double kLinearOmega = 1e-5;
// Up to this angle sin(x) / x = 1 - x^2/6 + x^4/120 - x^6/5040 within 4e-10.
constexpr double kSmallOmega = 0.5;

template <bool kSmall>
[[gnu::always_inline]] inline void Moving(int n, const float* __restrict tau, const float* __restrict dx,
                                          const float* __restrict dy, const float* __restrict dz, int segments,
                                          const CameraPath::Segments& S, float* __restrict ox, float* __restrict oy,
                                          float* __restrict oz, float* __restrict wx, float* __restrict wy,
                                          float* __restrict wz) {
  const float *__restrict aw = S.aw.data(), *__restrict ax = S.ax.data(), *__restrict ay = S.ay.data(),
                          *__restrict az = S.az.data();
  const float *__restrict bw = S.bw.data(), *__restrict bx = S.bx.data(), *__restrict by = S.by.data(),
                          *__restrict bz = S.bz.data();
  const float *__restrict omega = S.omega.data(), *__restrict inv_sin = S.inv_sin.data(),
                          *__restrict inv_sinc = S.inv_sinc.data();
  const float *__restrict p0x = S.p0x.data(), *__restrict p0y = S.p0y.data(), *__restrict p0z = S.p0z.data();
  const float *__restrict p1x = S.p1x.data(), *__restrict p1y = S.p1y.data(), *__restrict p1z = S.p1z.data();
  const float fseg = static_cast<float>(segments);
  for (int i = 0; i < n; ++i) {
    const float x = tau[i] * fseg;
    const std::int32_t k = fmath::SelectInt(static_cast<std::int32_t>(x) < segments - 1, static_cast<std::int32_t>(x),
                                            segments - 1);
    const float f = x - static_cast<float>(k);
    const float w = omega[k];
    float a, b;
    if constexpr (kSmall) {
      // (1 - f) S((1 - f) W) / S(W) and f S(f W) / S(W), S(x) = sin(x) / x; S(0) = 1 gives the linear
      // weights.
      const float xa = (1.0f - f) * w, xb = f * w, xa2 = xa * xa, xb2 = xb * xb;
      const float sa = 1.0f - xa2 * (1.0f / 6 - xa2 * (1.0f / 120 - xa2 * (1.0f / 5040)));
      const float sb = 1.0f - xb2 * (1.0f / 6 - xb2 * (1.0f / 120 - xb2 * (1.0f / 5040)));
      a = (1.0f - f) * sa * inv_sinc[k];
      b = f * sb * inv_sinc[k];
    } else {
      float sa, ca, sb, cb;
      fmath::SinCos((1.0f - f) * w, &sa, &ca);
      fmath::SinCos(f * w, &sb, &cb);
      const float is = inv_sin[k];
      const bool linear = is == 0.0f;
      a = fmath::Select(linear, 1.0f - f, sa * is);
      b = fmath::Select(linear, f, sb * is);
    }
    float qw = a * aw[k] + b * bw[k], qx = a * ax[k] + b * bx[k], qy = a * ay[k] + b * by[k], qz = a * az[k] + b * bz[k];
    const float inv = 1.0f / std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    qw *= inv, qx *= inv, qy *= inv, qz *= inv;
    // v' = v + 2 w (q x v) + 2 q x (q x v)
    const float tx = 2.0f * (qy * dz[i] - qz * dy[i]);
    const float ty = 2.0f * (qz * dx[i] - qx * dz[i]);
    const float tz = 2.0f * (qx * dy[i] - qy * dx[i]);
    wx[i] = dx[i] + qw * tx + (qy * tz - qz * ty);
    wy[i] = dy[i] + qw * ty + (qz * tx - qx * tz);
    wz[i] = dz[i] + qw * tz + (qx * ty - qy * tx);
    ox[i] = p0x[k] + f * (p1x[k] - p0x[k]);
    oy[i] = p0y[k] + f * (p1y[k] - p0y[k]);
    oz[i] = p0z[k] + f * (p1z[k] - p0z[k]);
  }
}

EYECATCH_SIMD_CLONES
void MovingRays(int n, const float* tau, const float* dx, const float* dy, const float* dz, int segments,
                const CameraPath::Segments& S, float* ox, float* oy, float* oz, float* wx, float* wy, float* wz) {
  Moving<false>(n, tau, dx, dy, dz, segments, S, ox, oy, oz, wx, wy, wz);
}

EYECATCH_SIMD_CLONES
void SmallAngleRays(int n, const float* tau, const float* dx, const float* dy, const float* dz, int segments,
                    const CameraPath::Segments& S, float* ox, float* oy, float* oz, float* wx, float* wy, float* wz) {
  Moving<true>(n, tau, dx, dy, dz, segments, S, ox, oy, oz, wx, wy, wz);
}

EYECATCH_SIMD_CLONES
void StaticRays(int n, const float* __restrict dx, const float* __restrict dy, const float* __restrict dz,
                const float* __restrict R, const float* __restrict p, float* __restrict ox, float* __restrict oy,
                float* __restrict oz, float* __restrict wx, float* __restrict wy, float* __restrict wz) {
  for (int i = 0; i < n; ++i) {
    wx[i] = R[0] * dx[i] + R[3] * dy[i] + R[6] * dz[i];
    wy[i] = R[1] * dx[i] + R[4] * dy[i] + R[7] * dz[i];
    wz[i] = R[2] * dx[i] + R[5] * dy[i] + R[8] * dz[i];
    ox[i] = p[0], oy[i] = p[1], oz[i] = p[2];
  }
}

}  // namespace

CameraPath::CameraPath(std::span<const Eigen::Isometry3d> keyframes) : keys_(keyframes.begin(), keyframes.end()) {
  EYECATCH_CHECK(!keys_.empty(), "a camera path needs a keyframe");
  for (const auto& X : keys_) moving_ = moving_ || X.matrix() != keys_.front().matrix();
  R_ = keys_.front().linear().cast<float>();
  p_ = keys_.front().translation().cast<float>();
  if (!moving_) return;
  const int segments = static_cast<int>(keys_.size()) - 1;
  auto push = [](std::vector<float>& v, double x) { v.push_back(static_cast<float>(x)); };
  for (int k = 0; k < segments; ++k) {
    const Eigen::Quaterniond a(keys_[k].linear());
    Eigen::Quaterniond b(keys_[k + 1].linear());
    if (a.dot(b) < 0) b.coeffs() = -b.coeffs();
    // The slerp angle, accurate when small: half the angle between the two 4-vectors' directions.
    const double omega = 2.0 * std::atan2((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
    push(seg_.aw, a.w()), push(seg_.ax, a.x()), push(seg_.ay, a.y()), push(seg_.az, a.z());
    push(seg_.bw, b.w()), push(seg_.bx, b.x()), push(seg_.by, b.y()), push(seg_.bz, b.z());
    push(seg_.omega, omega);
    push(seg_.inv_sin, omega < kLinearOmega ? 0.0 : 1.0 / std::sin(omega));
    push(seg_.inv_sinc, omega < kLinearOmega ? 1.0 : omega / std::sin(omega));
    small_ = small_ && omega <= kSmallOmega;
    const Eigen::Vector3d p0 = keys_[k].translation(), p1 = keys_[k + 1].translation();
    push(seg_.p0x, p0.x()), push(seg_.p0y, p0.y()), push(seg_.p0z, p0.z());
    push(seg_.p1x, p1.x()), push(seg_.p1y, p1.y()), push(seg_.p1z, p1.z());
  }
}

void CameraPath::ToWorld(std::span<const float> tau, const float* dx_C, const float* dy_C, const float* dz_C,
                         float* ox_W, float* oy_W, float* oz_W, float* dx_W, float* dy_W, float* dz_W) const {
  const int n = static_cast<int>(tau.size());
  if (!moving_) {
    StaticRays(n, dx_C, dy_C, dz_C, R_.data(), p_.data(), ox_W, oy_W, oz_W, dx_W, dy_W, dz_W);
    return;
  }
  const int segments = static_cast<int>(seg_.omega.size());
  if (small_) {
    SmallAngleRays(n, tau.data(), dx_C, dy_C, dz_C, segments, seg_, ox_W, oy_W, oz_W, dx_W, dy_W, dz_W);
  } else {
    MovingRays(n, tau.data(), dx_C, dy_C, dz_C, segments, seg_, ox_W, oy_W, oz_W, dx_W, dy_W, dz_W);
  }
}

Eigen::Isometry3d CameraPath::PoseAt(double tau) const {
  if (keys_.size() == 1) return keys_.front();
  const int segments = static_cast<int>(keys_.size()) - 1;
  const double x = std::clamp(tau, 0.0, 1.0) * segments;
  const int k = std::min(static_cast<int>(x), segments - 1);
  const double f = x - k;
  const Eigen::Quaterniond a(keys_[k].linear()), b(keys_[k + 1].linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = a.slerp(f, b).toRotationMatrix();
  X.translation() = (1 - f) * keys_[k].translation() + f * keys_[k + 1].translation();
  return X;
}

}  // namespace eyecatch::render::internal
