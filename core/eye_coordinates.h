#pragma once
// The eye-frame measurement space: z = [azimuth, elevation, range] of a point p_E in the eye frame E,
//   azimuth = atan2(y, x), elevation = atan2(z, hypot(x, y)), range = |p_E|.
// Near the visual axis the two angles are the retinal position (left and up positive); range is depth
// along the ray. Templated on the scalar so one h(x) serves the filters in double and Ceres in Jets.

#include <cmath>

#include <Eigen/Core>

namespace eyecatch {

template <typename T>
Eigen::Matrix<T, 3, 1> EyeSphericalFromPoint(const Eigen::Matrix<T, 3, 1>& p_E) {
  using std::atan2, std::sqrt;
  const T rho2 = p_E.x() * p_E.x() + p_E.y() * p_E.y();
  return {atan2(p_E.y(), p_E.x()), atan2(p_E.z(), sqrt(rho2)), sqrt(rho2 + p_E.z() * p_E.z())};
}

template <typename T>
Eigen::Matrix<T, 3, 1> PointFromEyeSpherical(const Eigen::Matrix<T, 3, 1>& z) {
  using std::cos, std::sin;
  const T c = cos(z[1]);
  return z[2] * Eigen::Matrix<T, 3, 1>(c * cos(z[0]), c * sin(z[0]), sin(z[1]));
}

}  // namespace eyecatch
