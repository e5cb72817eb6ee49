#pragma once
// The foveated retina camera (README, "Frames, units and the camera"). Pixel spacing follows human acuity,
//   MAR(e) = MAR0 (1 + e / E2),
// so a pixel at radius r from the image centre looks along eccentricity
//   e(r) = E2 (exp(r MAR0 / E2) - 1),          r(e) = (E2 / MAR0) log(1 + e / E2),
// around the visual axis, at the polar angle of the pixel. de/dr = MAR0 exp(r MAR0/E2) = MAR(e):
// the radial size of a pixel is exactly the minimum angle of resolution at its eccentricity.
// The horizontal field of view is 2 e(W / 2): the image edge midpoints. Corners see further out; a
// pixel is valid while e(r) < pi (beyond, the ray would wrap round the back).
//
// Two of image size, MAR0 and field of view fix the third: the constructor takes size and MAR0,
// FromFieldOfView size and field of view, SizeForFieldOfView gives the size for MAR0 and field of view
// (the scene loader derives the missing one and reports it).

#include "core/camera_model.h"

namespace eyecatch {

class FoveatedCamera final : public CameraModel {
 public:
  // mar0_rad: angular size of a central pixel; e2_rad: the eccentricity at which MAR doubles.
  FoveatedCamera(int width, int height, double mar0_rad, double e2_rad);

  // Two of image size, MAR0 and field of view fix the third.
  static FoveatedCamera FromFieldOfView(int width, int height, double fov_rad, double e2_rad);
  // The image size that gives `mar0_rad` over `fov_rad`: the width, rounded up to even, square image.
  static int SizeForFieldOfView(double fov_rad, double mar0_rad, double e2_rad);

  int width() const override { return width_; }
  int height() const override { return height_; }
  Eigen::Vector3d PixelToRay(const Eigen::Vector2d& uv) const override;
  std::optional<Eigen::Vector2d> RayToPixel(const Eigen::Vector3d& dir_E) const override;
  bool IsValidPixel(const Eigen::Vector2d& uv) const override;
  double PixelAngularSize(const Eigen::Vector2d& uv) const override;
  double HalfFieldOfView() const override { return EccentricityAtRadius(0.5 * width_); }
  CameraDescription Describe() const override;
  void PixelsToRays(std::span<const Eigen::Vector2d> uv, std::span<Eigen::Vector3d> dir_E) const override;
  void PixelsToRaysSoA(std::span<const float> u, std::span<const float> v, std::span<float> x_E, std::span<float> y_E,
                       std::span<float> z_E) const override;
  // Per pixel: the centre's radius r0, E0 = E2 exp(k r0) and the sine and cosine of e(r0); per sample
  // the step from there, e = e(r0) + E0 (exp(k (r - r0)) - 1), by short series (exact to float when
  // a pixel spans little eccentricity, which every sensible camera's does; otherwise the full map).
  void PixelSamplesToRaysSoA(int n, int samples, const float* cu, const float* cv, const float* ju, const float* jv,
                             float* x_E, float* y_E, float* z_E) const override;
  bool AllPixelsValid() const override;

  double mar0_rad() const { return mar0_; }
  double e2_rad() const { return e2_; }
  Eigen::Vector2d centre() const { return {cu_, cv_}; }
  double EccentricityAtRadius(double r_px) const;
  double RadiusAtEccentricity(double e_rad) const;

 private:
  int width_, height_;
  double mar0_, e2_;
  double cu_, cv_;   // image centre in pixel coordinates
  double k_;         // MAR0 / E2
};

}  // namespace eyecatch
