#pragma once
// A distortion-free fisheye: the equidistant projection, OpenCV's fisheye model with D = 0. The angle
// theta between a ray and the optical axis is proportional to the distance from the principal point,
//   (u, v) = (cx, cy) + theta (fx a, fy b) / |(a, b)|,    theta = atan2(|(y_E, z_E)|, x_E),
// with (a, b) = (-y_E, -z_E) the ray's direction across the image. Every pixel subtends about the same
// angle 1/f, so it is the uniform-acuity image that the foveated retina is compared with; unlike a
// pinhole it covers fields of view up to 360 degrees (pixels with theta >= pi are invalid).

#include "core/camera_model.h"

namespace eyecatch {

class FisheyeCamera final : public CameraModel {
 public:
  FisheyeCamera(int width, int height, double fx, double fy, double cx, double cy);
  // Square pixels, principal point at the image centre, horizontal field of view fov_rad.
  static FisheyeCamera FromFieldOfView(int width, int height, double fov_rad);

  int width() const override { return width_; }
  int height() const override { return height_; }
  Eigen::Vector3d PixelToRay(const Eigen::Vector2d& uv) const override;
  std::optional<Eigen::Vector2d> RayToPixel(const Eigen::Vector3d& dir_E) const override;
  bool IsValidPixel(const Eigen::Vector2d& uv) const override;
  bool AllPixelsValid() const override;
  double PixelAngularSize(const Eigen::Vector2d& uv) const override;
  double HalfFieldOfView() const override;
  CameraDescription Describe() const override;
  void PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E, std::span<float> y_E,
                       std::span<float> z_E) const override;

  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

 private:
  double Theta(const Eigen::Vector2d& uv) const;

  int width_, height_;
  double fx_, fy_, cx_, cy_;
};

}  // namespace eyecatch
