#include "perception/internal/binned_camera.h"

#include "core/check.h"

namespace eyecatch::perception::internal {

BinnedCamera::BinnedCamera(const CameraModel& base, int s) : base_(base), s_(s) {
  EYECATCH_CHECK(s >= 1 && base.width() / s > 0 && base.height() / s > 0, "binning factor does not fit the image");
}

std::optional<Eigen::Vector2d> BinnedCamera::RayToPixel(const Eigen::Vector3d& dir_E) const {
  const auto uv = base_.RayToPixel(dir_E);
  if (!uv) return std::nullopt;
  const Eigen::Vector2d b = FromBase(*uv);
  // The base's last columns and rows that fill no whole bin are not in the binned image.
  if (b.x() < -0.5 || b.y() < -0.5 || b.x() > width() - 0.5 || b.y() > height() - 0.5) return std::nullopt;
  return b;
}

CameraDescription BinnedCamera::Describe() const {
  CameraDescription d = base_.Describe();
  d.params.emplace_back("binning", s_);
  return d;
}

}  // namespace eyecatch::perception::internal
