#include "motor/hand_controller.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "motor/interception.h"

namespace eyecatch::motor {

HandOptions HandOptions::FromScene(const scenes::MotorOptions& m, bool right_hand) {
  HandOptions o;
  o.duration_s = m.hand_duration_s;
  o.ready_depression_rad = DegToRad(m.ready_depression_deg);
  o.ready_distance_m = m.ready_distance_m;
  o.ready_lateral_m = right_hand ? -0.12 : 0.12;
  o.catch_distance_m = m.catch_distance_m;
  o.decision_sigma_m = m.decision_sigma_m;
  o.min_final_duration_s = m.min_final_duration_s;
  return o;
}

const char* HandPhaseName(HandPhase phase) {
  switch (phase) {
    case HandPhase::kRest: return "rest";
    case HandPhase::kReactive: return "reactive";
    case HandPhase::kProactive: return "proactive";
  }
  return "?";
}

HandState HandController::Initial(const Eigen::Vector3d& palm_W) const {
  HandState s;
  s.target = SubmovementSequence<3>(palm_W);
  return s;
}

void HandController::MoveToward(HandState& s, double t, double duration, const Eigen::Vector3d& p, bool final) const {
  s.target.MoveTo(t, duration, p);
  s.log.push_back({t, t + duration, final});
}

void HandController::Step(HandState& s, const HandContext& c) const {
  if (s.phase != HandPhase::kReactive || !c.estimate || !*c.estimate) return;
  const auto hit = FindInterception(**c.estimate, c.head_centre_W, options_.catch_distance_m, options_.horizon_s, c.model);
  if (!hit) return;
  s.decision_variable_m = hit->sigma_m;
  if (hit->sigma_m >= options_.decision_sigma_m) return;
  // Decision: the final submovement, arriving when the ball does.
  s.phase = HandPhase::kProactive;
  s.decision_s = c.t_s;
  s.intercept_t_s = hit->t_s;
  s.intercept_W = hit->p_W;
  MoveToward(s, c.t_s, std::max(options_.min_final_duration_s, hit->t_s - c.t_s), hit->p_W, true);
}

void HandController::ApproachPath(HandState& s, const HandContext& c) const {
  const Interception near = ClosestApproach(**c.estimate, c.shoulder_W, options_.horizon_s, c.model);
  Eigen::Vector3d goal = near.p_W;
  const Eigen::Vector3d from_shoulder = goal - c.shoulder_W;
  if (from_shoulder.norm() > options_.reach_m) goal = c.shoulder_W + from_shoulder.normalized() * options_.reach_m;
  const Eigen::Vector3d now = s.target.Position(c.t_s);
  // Minimum-jerk peak speed is 1.875 D / T: keep it under the limit.
  const double duration = std::max(options_.duration_s, 1.875 * (goal - now).norm() / options_.max_speed_mps);
  MoveToward(s, c.t_s, duration, goal, false);
}

void HandController::OnProgram(HandState& s, const HandContext& c) const {
  if (s.phase == HandPhase::kProactive) {
    if (!c.estimate || !*c.estimate) return;
    const auto hit = FindInterception(**c.estimate, c.head_centre_W, options_.catch_distance_m, options_.horizon_s, c.model);
    if (!hit) return;  // the ball is already inside the sphere: the last plan stands
    s.decision_variable_m = hit->sigma_m;
    s.intercept_t_s = hit->t_s;
    s.intercept_W = hit->p_W;
    MoveToward(s, c.t_s, std::max(options_.min_final_duration_s, hit->t_s - c.t_s), hit->p_W, true);
    return;
  }
  s.phase = HandPhase::kReactive;
  if (c.estimate && *c.estimate && (**c.estimate).v_W().z() <= 0.0 &&
      !FindInterception(**c.estimate, c.head_centre_W, options_.catch_distance_m, options_.horizon_s, c.model)) {
    // Past the apex and the path misses the sphere: no decision can come; go for the path's closest
    // reachable point instead of the ready pose.
    ApproachPath(s, c);
    return;
  }
  // Eq. (6): the ready pose in the eye frame, carried to the world.
  const double d = options_.ready_distance_m, a = options_.ready_depression_rad;
  const Eigen::Vector3d p_ready_E(d * std::cos(a), options_.ready_lateral_m, -d * std::sin(a));
  MoveToward(s, c.t_s, options_.duration_s, c.X_WE * p_ready_E, false);
}

}  // namespace eyecatch::motor
