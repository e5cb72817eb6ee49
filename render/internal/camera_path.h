#pragma once
// The camera's pose over the exposure. Keyframes X_WC_k at equal steps of the exposure fraction tau
// (k / (K - 1)); between two keyframes the orientation follows the slerp of their quaternions and the
// position moves linearly. That is what makes a saccade smear the image: each sample's ray leaves the
// eye as it was oriented at that sample's time.
//
// Rays are produced in batches (structure of arrays, float) from camera-frame directions d_C and
// times tau: o_W = p_WC(tau), d_W = R_WC(tau) d_C. The slerp weights sin((1 - f) W) / sin W and
// sin(f W) / sin W take a sine-free series when every segment turns by at most 0.5 rad (a saccade
// turns the eye a few degrees per exposure).

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

namespace eyecatch::render::internal {

class CameraPath {
 public:
  explicit CameraPath(std::span<const Eigen::Isometry3d> keyframes);

  bool moving() const { return moving_; }

  // n = tau.size() rays: camera-frame directions in, world origins and directions out.
  void ToWorld(std::span<const float> tau, const float* dx_C, const float* dy_C, const float* dz_C, float* ox_W,
               float* oy_W, float* oz_W, float* dx_W, float* dy_W, float* dz_W) const;

  // The pose at tau in double (the same path; for tests and metadata).
  Eigen::Isometry3d PoseAt(double tau) const;

  // Per segment, in float, structure of arrays (so the per-ray gathers vectorise): the two
  // quaternions (shortest arc), the slerp angle W with 1 / sin W and W / sin W, the two positions.
  struct Segments {
    std::vector<float> aw, ax, ay, az, bw, bx, by, bz, omega, inv_sin, inv_sinc, p0x, p0y, p0z, p1x, p1y, p1z;
  };

 private:
  std::vector<Eigen::Isometry3d> keys_;
  bool moving_ = false;
  bool small_ = true;  // every segment's slerp angle small: the sine-free weights
  Segments seg_;
  Eigen::Matrix3f R_;
  Eigen::Vector3f p_;
};

}  // namespace eyecatch::render::internal
