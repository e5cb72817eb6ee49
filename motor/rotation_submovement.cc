#include "motor/rotation_submovement.h"

#include <cmath>

#include "core/units.h"

namespace eyecatch::motor {

Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a.normalized(), v = b.normalized();
  const Eigen::Vector3d axis = u.cross(v);
  const double s = axis.norm(), c = u.dot(v);
  if (s > 1e-12) return Eigen::AngleAxisd(std::atan2(s, c), axis / s).toRotationMatrix();
  if (c > 0) return Eigen::Matrix3d::Identity();
  // Opposite: half a turn about any axis normal to u.
  const Eigen::Vector3d n = std::abs(u.x()) < 0.9 ? u.cross(Eigen::Vector3d::UnitX()) : u.cross(Eigen::Vector3d::UnitY());
  return Eigen::AngleAxisd(kPi, n.normalized()).toRotationMatrix();
}

}  // namespace eyecatch::motor
