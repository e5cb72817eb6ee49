#pragma once
// A camera model seen through s x s binning: pixel (i, j) of the binned image is the mean of the base
// pixels [s i, s i + s) x [s j, s j + s), so its centre is the base's s uv + (s - 1) / 2. The detector
// measures a ball predicted large on such an image (ball_detector.cc: work at the ball's scale, not
// its pixel count); every step it takes runs on rays, so the binned model is all it needs. Keeps the
// base by reference.

#include "core/camera_model.h"

namespace eyecatch::perception::internal {

class BinnedCamera final : public CameraModel {
 public:
  BinnedCamera(const CameraModel& base, int s);

  int width() const override { return base_.width() / s_; }
  int height() const override { return base_.height() / s_; }
  int factor() const { return s_; }
  Eigen::Vector2d ToBase(const Eigen::Vector2d& uv) const { return s_ * uv + Eigen::Vector2d::Constant(0.5 * (s_ - 1)); }
  Eigen::Vector2d FromBase(const Eigen::Vector2d& uv) const { return (uv - Eigen::Vector2d::Constant(0.5 * (s_ - 1))) / s_; }

  Eigen::Vector3d PixelToRay(const Eigen::Vector2d& uv) const override { return base_.PixelToRay(ToBase(uv)); }
  std::optional<Eigen::Vector2d> RayToPixel(const Eigen::Vector3d& dir_E) const override;
  bool IsValidPixel(const Eigen::Vector2d& uv) const override { return base_.IsValidPixel(ToBase(uv)); }
  double PixelAngularSize(const Eigen::Vector2d& uv) const override { return s_ * base_.PixelAngularSize(ToBase(uv)); }
  double HalfFieldOfView() const override { return base_.HalfFieldOfView(); }
  // The base's, with "binning" = s appended (MakeCamera does not rebuild it: it is the detector's own).
  CameraDescription Describe() const override;
  bool AllPixelsValid() const override { return base_.AllPixelsValid(); }

 private:
  const CameraModel& base_;
  int s_;
};

}  // namespace eyecatch::perception::internal
