#include "motor/eye_in_head.h"

#include <Eigen/Geometry>

#include "core/rotation.h"

namespace eyecatch::motor {

EyeInHead EyeInHeadFor(const Eigen::Matrix3d& R_WS, const Eigen::Vector3d& gaze_dir_W, double range_rad) {
  EyeInHead out;
  Eigen::Vector3d d_S = R_WS.transpose() * gaze_dir_W;
  const double ecc = AngleBetween(d_S, Eigen::Vector3d::UnitX());
  if (ecc > range_rad) {
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitX().cross(d_S).normalized();
    d_S = Eigen::AngleAxisd(range_rad, axis) * Eigen::Vector3d::UnitX();
    out.at_range_limit = true;
  }
  const Eigen::Vector2d eye = AzElFromDirection(d_S);
  out.R_SE = RotationFromAzEl(eye.x(), eye.y());
  return out;
}

}  // namespace eyecatch::motor
