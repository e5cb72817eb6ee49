#pragma once
// Rotations and gaze angles. A gaze (or head) direction is parametrised by azimuth (about +z, positive
// to the left) and elevation (positive up): d = (cos el cos az, cos el sin az, sin el). The rotation
// that carries the x axis onto d without torsion about the world vertical is Rz(az) Ry(-el) (a Fick
// gimbal; Donders' law holds by construction).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace eyecatch {

template <typename T>
Eigen::Matrix<T, 3, 3> RotZ(T angle) {
  using std::cos, std::sin;
  Eigen::Matrix<T, 3, 3> R;
  R << cos(angle), -sin(angle), T(0), sin(angle), cos(angle), T(0), T(0), T(0), T(1);
  return R;
}

template <typename T>
Eigen::Matrix<T, 3, 3> RotY(T angle) {
  using std::cos, std::sin;
  Eigen::Matrix<T, 3, 3> R;
  R << cos(angle), T(0), sin(angle), T(0), T(1), T(0), -sin(angle), T(0), cos(angle);
  return R;
}

template <typename T>
Eigen::Matrix<T, 3, 3> RotX(T angle) {
  using std::cos, std::sin;
  Eigen::Matrix<T, 3, 3> R;
  R << T(1), T(0), T(0), T(0), cos(angle), -sin(angle), T(0), sin(angle), cos(angle);
  return R;
}

inline Eigen::Vector3d DirectionFromAzEl(double az, double el) {
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

// (azimuth, elevation) of a non-zero vector.
inline Eigen::Vector2d AzElFromDirection(const Eigen::Vector3d& d) {
  return {std::atan2(d.y(), d.x()), std::atan2(d.z(), std::hypot(d.x(), d.y()))};
}

inline Eigen::Matrix3d RotationFromAzEl(double az, double el) { return RotZ(az) * RotY(-el); }

// A frame at `position` whose x axis points at `target` (a different point), without torsion.
inline Eigen::Isometry3d PoseLookingAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = position;
  const Eigen::Vector2d d = AzElFromDirection(target - position);
  X.linear() = RotationFromAzEl(d.x(), d.y());
  return X;
}

// Angle between two non-zero vectors, accurate at small and large angles.
inline double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * 3.14159265358979323846);
  return a;
}

}  // namespace eyecatch
