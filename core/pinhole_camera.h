#pragma once
// A pinhole camera with OpenCV intrinsics (fx, fy, cx, cy; no distortion), for datasets that want
// ordinary images and for the third-person view. OpenCV's camera frame C has x right, y down, z
// forward; the eye frame E has x forward, y left, z up, so p_C = (-y_E, -z_E, x_E).

#include "core/camera_model.h"

namespace eyecatch {

class PinholeCamera final : public CameraModel {
 public:
  PinholeCamera(int width, int height, double fx, double fy, double cx, double cy);
  // Square pixels, principal point at the image centre, horizontal field of view fov_rad.
  static PinholeCamera FromFieldOfView(int width, int height, double fov_rad);

  int width() const override { return width_; }
  int height() const override { return height_; }
  Eigen::Vector3d PixelToRay(const Eigen::Vector2d& uv) const override;
  void PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E, std::span<float> y_E,
                       std::span<float> z_E) const override;
  std::optional<Eigen::Vector2d> RayToPixel(const Eigen::Vector3d& dir_E) const override;
  double PixelAngularSize(const Eigen::Vector2d& uv) const override;
  double HalfFieldOfView() const override;
  CameraDescription Describe() const override;

  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

 private:
  int width_, height_;
  double fx_, fy_, cx_, cy_;
};

}  // namespace eyecatch
