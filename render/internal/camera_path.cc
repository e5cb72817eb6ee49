#include "render/internal/camera_path.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/float_math.h"

namespace eyecatch::render::internal {
namespace {

// Below this slerp angle the weights are linear (the difference is under float resolution).
constexpr double kLinearOmega = 1e-5;

EYECATCH_SIMD_CLONES
void MovingRays(std::size_t n, const float* __restrict tau, const float* __restrict dx, const float* __restrict dy,
                const float* __restrict dz, int segments, const float* __restrict q0, const float* __restrict q1,
                const float* __restrict omega, const float* __restrict inv_sin, const float* __restrict p0,
                const float* __restrict p1, float* __restrict ox, float* __restrict oy, float* __restrict oz,
                float* __restrict wx, float* __restrict wy, float* __restrict wz) {
  const float fseg = static_cast<float>(segments);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = tau[i] * fseg;
    std::int32_t k = static_cast<std::int32_t>(x);
    k = k < segments - 1 ? k : segments - 1;
    const float f = x - static_cast<float>(k);
    // Slerp weights sin((1 - f) W) / sin W and sin(f W) / sin W (linear when W is tiny: inv_sin = 0).
    const float w = omega[k], is = inv_sin[k];
    float sa, ca, sb, cb;
    fmath::SinCos((1.0f - f) * w, &sa, &ca);
    fmath::SinCos(f * w, &sb, &cb);
    const bool linear = is == 0.0f;
    const float a = fmath::Select(linear, 1.0f - f, sa * is), b = fmath::Select(linear, f, sb * is);
    float qw = a * q0[4 * k + 0] + b * q1[4 * k + 0];
    float qx = a * q0[4 * k + 1] + b * q1[4 * k + 1];
    float qy = a * q0[4 * k + 2] + b * q1[4 * k + 2];
    float qz = a * q0[4 * k + 3] + b * q1[4 * k + 3];
    const float inv = 1.0f / std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
    qw *= inv, qx *= inv, qy *= inv, qz *= inv;
    // v' = v + 2 w (q x v) + 2 q x (q x v)
    const float tx = 2.0f * (qy * dz[i] - qz * dy[i]);
    const float ty = 2.0f * (qz * dx[i] - qx * dz[i]);
    const float tz = 2.0f * (qx * dy[i] - qy * dx[i]);
    wx[i] = dx[i] + qw * tx + (qy * tz - qz * ty);
    wy[i] = dy[i] + qw * ty + (qz * tx - qx * tz);
    wz[i] = dz[i] + qw * tz + (qx * ty - qy * tx);
    ox[i] = p0[3 * k + 0] + f * (p1[3 * k + 0] - p0[3 * k + 0]);
    oy[i] = p0[3 * k + 1] + f * (p1[3 * k + 1] - p0[3 * k + 1]);
    oz[i] = p0[3 * k + 2] + f * (p1[3 * k + 2] - p0[3 * k + 2]);
  }
}

EYECATCH_SIMD_CLONES
void StaticRays(std::size_t n, const float* __restrict dx, const float* __restrict dy, const float* __restrict dz,
                const float* __restrict R, const float* __restrict p, float* __restrict ox, float* __restrict oy,
                float* __restrict oz, float* __restrict wx, float* __restrict wy, float* __restrict wz) {
  for (std::size_t i = 0; i < n; ++i) {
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
  for (int k = 0; k < segments; ++k) {
    const Eigen::Quaterniond a(keys_[k].linear());
    Eigen::Quaterniond b(keys_[k + 1].linear());
    if (a.dot(b) < 0) b.coeffs() = -b.coeffs();
    // The slerp angle, accurate when small: half the angle between the two 4-vectors' directions.
    const double omega = 2.0 * std::atan2((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
    auto append = [](std::vector<float>& out, const Eigen::Quaterniond& q) {
      out.insert(out.end(), {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                             static_cast<float>(q.z())});
    };
    append(q0_, a);
    append(q1_, b);
    omega_.push_back(static_cast<float>(omega));
    inv_sin_.push_back(omega < kLinearOmega ? 0.0f : static_cast<float>(1.0 / std::sin(omega)));
    for (int c = 0; c < 3; ++c) {
      p0_.push_back(static_cast<float>(keys_[k].translation()[c]));
      p1_.push_back(static_cast<float>(keys_[k + 1].translation()[c]));
    }
  }
}

void CameraPath::ToWorld(std::span<const float> tau, const float* dx_C, const float* dy_C, const float* dz_C,
                         float* ox_W, float* oy_W, float* oz_W, float* dx_W, float* dy_W, float* dz_W) const {
  if (!moving_) {
    StaticRays(tau.size(), dx_C, dy_C, dz_C, R_.data(), p_.data(), ox_W, oy_W, oz_W, dx_W, dy_W, dz_W);
    return;
  }
  MovingRays(tau.size(), tau.data(), dx_C, dy_C, dz_C, static_cast<int>(omega_.size()), q0_.data(), q1_.data(),
             omega_.data(), inv_sin_.data(), p0_.data(), p1_.data(), ox_W, oy_W, oz_W, dx_W, dy_W, dz_W);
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
