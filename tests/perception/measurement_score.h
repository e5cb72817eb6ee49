#pragma once
// The detector's test helpers: options for a scene's ball, and a measurement scored against the truth.

#include <cmath>

#include <Eigen/Core>

#include "core/eye_coordinates.h"
#include "core/measurement.h"
#include "core/rotation.h"
#include "perception/ball_detector.h"
#include "scenes/scene.h"

namespace eyecatch::testing {

inline perception::DetectorOptions OptionsFor(const scenes::Scene& s) {
  perception::DetectorOptions o;
  o.ball_color = s.ball.color;
  o.ball_radius_m = s.ball.radius_m;
  return o;
}

// A measurement against the truth p_E (in the measurement's own eye frame).
struct Score {
  double direction_md;  // Mahalanobis distance of the (az, el) error
  double depth_nd;      // |range error| / sigma_range
  double angle_rad;     // angle between measured and true direction
  double sigma_rad;     // rms of the direction's two sigmas (on the sphere)
  Eigen::Vector2d normalised;  // az and el errors over their sigmas
  double depth_norm;           // signed range error over sigma
};

inline Score ScoreOf(const BallMeasurement& m, const Eigen::Vector3d& p_E) {
  const Eigen::Vector3d zt = EyeSphericalFromPoint<double>(p_E);
  Eigen::Vector3d e = m.z - zt;
  e[0] = WrapAngle(e[0]);
  Score s;
  s.direction_md = std::sqrt(e.head<2>().dot(m.R.topLeftCorner<2, 2>().inverse() * e.head<2>()));
  s.depth_nd = std::abs(e[2]) / std::sqrt(m.R(2, 2));
  s.angle_rad = AngleBetween(PointFromEyeSpherical<double>(m.z), p_E);
  s.sigma_rad = std::sqrt(0.5 * (m.R(0, 0) * std::pow(std::cos(m.z[1]), 2) + m.R(1, 1)));
  s.normalised = Eigen::Vector2d(e[0] / std::sqrt(m.R(0, 0)), e[1] / std::sqrt(m.R(1, 1)));
  s.depth_norm = e[2] / std::sqrt(m.R(2, 2));
  return s;
}

}  // namespace eyecatch::testing
