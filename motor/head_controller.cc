#include "motor/head_controller.h"

#include <cmath>

#include <Eigen/Geometry>

#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::motor {

HeadOptions HeadOptions::FromScene(const scenes::MotorOptions& m) {
  HeadOptions o;
  o.enabled = m.head;
  o.dead_zone_rad = DegToRad(m.head_dead_zone_deg);
  o.duration_s = m.head_duration_s;
  return o;
}

Eigen::Vector3d HeadController::Direction(const Eigen::Vector2d& q) {
  return RotZ(q.x()) * RotY(q.y()) * Eigen::Vector3d::UnitX();
}

Eigen::Vector2d HeadController::AnglesOf(const Eigen::Vector3d& d) {
  const Eigen::Vector2d az_el = AzElFromDirection(d);
  return {az_el.x(), -az_el.y()};
}

HeadState HeadController::Initial(const Eigen::Vector2d& q0) const {
  HeadState s;
  s.q = SubmovementSequence<2>(q0);
  return s;
}

void HeadController::OnProgram(HeadState& s, double t, const Eigen::Vector3d& gaze_dir_T) const {
  if (!options_.enabled) return;
  const Eigen::Vector3d h = Direction(s.q.destination());
  const Eigen::Vector3d g = gaze_dir_T.normalized();
  const double theta = AngleBetween(h, g);
  const double xi = std::max(0.0, theta - options_.dead_zone_rad);  // Eq. (4)
  if (xi <= 1e-6) return;
  const Eigen::Vector3d w = h.cross(g).normalized();
  const Eigen::Vector3d h_new = Eigen::AngleAxisd(xi, w) * h;     // Eq. (5): exp([w] xi) h
  const Eigen::Vector2d q_new = AnglesOf(h_new).cwiseMax(options_.lower).cwiseMin(options_.upper);
  s.q.MoveTo(t, options_.duration_s, q_new);
  s.log.push_back({t, t + options_.duration_s, xi});
}

}  // namespace eyecatch::motor
