#include "motor/head_controller.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::motor {

Eigen::Matrix3d HeadController::Rotation(const Eigen::Vector2d& q) { return RotZ(q.x()) * RotY(q.y()); }

Eigen::Vector3d HeadController::Direction(const Eigen::Vector2d& q) { return Rotation(q) * Eigen::Vector3d::UnitX(); }

Eigen::Vector2d HeadController::AnglesOf(const Eigen::Vector3d& d) {
  const Eigen::Vector2d az_el = AzElFromDirection(d);
  return {az_el.x(), -az_el.y()};
}

HeadState HeadController::Initial(const Eigen::Vector2d& q0) const {
  HeadState s;
  s.gaze_T = SubmovementSequence<3>(Direction(q0));
  return s;
}

double HeadController::AngularSpeed(const HeadState& s, double t) const {
  const Eigen::Vector3d g = s.gaze_T.Position(t), v = s.gaze_T.Velocity(t);
  // The part of the vector's velocity across its direction, over its length.
  return (v - g * (g.dot(v) / g.squaredNorm())).norm() / g.norm();
}

void HeadController::OnProgram(HeadState& s, double t, const Eigen::Vector3d& gaze_dir_T) const {
  if (!options_.enabled) return;
  const Eigen::Vector3d h = s.gaze_T.destination().normalized();
  const Eigen::Vector3d g = gaze_dir_T.normalized();
  const double theta = AngleBetween(h, g);
  const double xi = std::max(0.0, theta - options_.dead_zone_rad);  // Eq. (4)
  if (xi <= 1e-6) return;
  const Eigen::Vector3d w = h.cross(g).normalized();
  Eigen::Vector3d h_new = Eigen::AngleAxisd(xi, w) * h;  // h + b_i of Eq. (5)
  const Eigen::Vector2d q_new = AnglesOf(h_new).cwiseMax(options_.lower).cwiseMin(options_.upper);
  h_new = Direction(q_new);
  const double amplitude = AngleBetween(h, h_new);
  if (amplitude <= 1e-6) return;  // pinned at a neck limit
  s.gaze_T.MoveTo(t, options_.duration_s, h_new);
  s.log.push_back({t, t + options_.duration_s, amplitude});
}

}  // namespace eyecatch::motor
