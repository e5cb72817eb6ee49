#include "motor/hand_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/units.h"
#include "motor/interception.h"
#include "motor/min_jerk.h"

namespace eyecatch::motor {

HandState HandController::Initial(const Eigen::Vector3d& palm_W, const Eigen::Matrix3d& R_WH) const {
  HandState s;
  s.target = SubmovementSequence<3>(palm_W);
  s.R_WH = RotationSubmovementSequence(R_WH);
  return s;
}

double HandController::Grasp(const HandState& s, double t) const {
  if (!std::isfinite(s.grasp_closed_s)) return 0.0;
  return MinJerkPosition(s.grasp_closed_s - options_.grasp_duration_s, s.grasp_closed_s, t);
}

void HandController::MoveToward(HandState& s, double t, double duration, const Eigen::Vector3d& p, bool final) const {
  const Submovement<3>& sub = s.target.MoveTo(t, duration, p);
  s.log.push_back({t, t + duration, final, sub.b});
}

void HandController::TurnPalmTo(HandState& s, double t, double duration, const Eigen::Vector3d& normal_W,
                                Profile profile) const {
  const Eigen::Matrix3d& R_prev = s.R_WH.destination();
  s.R_WH.MoveTo(t, duration, MinimalRotation(R_prev * Eigen::Vector3d::UnitX(), normal_W) * R_prev, profile);
}

void HandController::Final(HandState& s, double t, const Interception& hit) const {
  const double duration = std::max(options_.min_final_duration_s, hit.t_s - t);
  s.intercept_t_s = hit.t_s;
  s.intercept_W = hit.p_W;
  MoveToward(s, t, duration, hit.p_W, true);
  // Palm against the ball's velocity: a 90 degree angle of attack.
  if (hit.v_W.norm() > 1e-6) TurnPalmTo(s, t, duration, -hit.v_W.normalized(), Profile::kMinJerk);
  s.grasp_closed_s = t + duration;
}

std::optional<Interception> HandController::Intercept(const HandState& s, const HandContext& c) const {
  const BallEstimate& e = **c.estimate;
  if (auto hit = FindReachableInterception(e, c.shoulder_W, options_.catch_distance_m, options_.reach_m,
                                           options_.horizon_s, c.model)) {
    return hit;
  }
  // Once the ball is inside the preferred sphere, a correction keeps the planned arrival time.
  if (!s.intercept_t_s || *s.intercept_t_s <= c.t_s) return std::nullopt;
  const BallEstimate p = PredictEstimate(e, *s.intercept_t_s, c.model);
  return Interception{*s.intercept_t_s, p.p_W(), p.v_W(), p.PositionSigma()};
}

double HandController::TimeNeeded(const HandState& s, const HandContext& c, const Interception& hit) const {
  const double distance = (hit.p_W - s.target.Position(c.t_s)).norm();
  // Minimum-jerk peak speed is 1.875 D / T: the shortest movement within the speed limit.
  return std::max(options_.min_final_duration_s, 1.875 * distance / options_.max_speed_mps);
}

void HandController::Step(HandState& s, const HandContext& c) const {
  if (s.phase != HandPhase::kReactive || !c.estimate || !*c.estimate) return;
  const auto hit = Intercept(s, c);
  if (!hit) return;
  s.decision_variable_m = hit->sigma_m;
  // The decision: the interception point is certain enough, the ball is seen falling, or waiting longer
  // would leave no time for the final movement and one correction after it.
  const double time_left = hit->t_s - c.t_s;
  const BallEstimate& e = **c.estimate;
  const bool certain = hit->sigma_m < options_.decision_sigma_m;
  // The ball is seen falling: its vertical velocity significantly below zero (people start the final
  // movement just after the apex, Amazeen et al. 2001; Yeo et al. 2012).
  const bool falling = e.v_W().z() < -options_.falling_sigmas * std::sqrt(e.P(5, 5));
  // Before the estimated apex the arrival time is too loosely known to hurry for.
  const bool deadline = e.v_W().z() <= 0.0 && time_left <= TimeNeeded(s, c, *hit) + options_.correction_s;
  if (!certain && !falling && !deadline) return;
  s.phase = HandPhase::kProactive;
  s.decision_s = c.t_s;
  Final(s, c.t_s, *hit);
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
  if (near.v_W.norm() > 1e-6) TurnPalmTo(s, c.t_s, duration, -near.v_W.normalized(), Profile::kMinJerk);
  // A last attempt: the grasp closes when the ball should pass nearest.
  s.grasp_closed_s = std::max(near.t_s, c.t_s + options_.grasp_duration_s);
}

void HandController::OnProgram(HandState& s, const HandContext& c) const {
  const bool have_estimate = c.estimate && *c.estimate;
  if (s.phase == HandPhase::kProactive) {
    if (!have_estimate) return;
    const auto hit = Intercept(s, c);
    if (!hit) return;  // the ball is past: the last plan stands
    s.decision_variable_m = hit->sigma_m;
    Final(s, c.t_s, *hit);
    return;
  }
  s.phase = HandPhase::kReactive;
  if (have_estimate && (**c.estimate).v_W().z() <= 0.0 && !Intercept(s, c)) {
    // Past the apex and the path never comes within reach: no decision can come; go for the path's
    // closest reachable point instead of the ready pose.
    ApproachPath(s, c);
    return;
  }
  // Eq. (6): the ready pose in the eye frame, carried to the world; the palm toward where the eye looks.
  // The eye frame is the one the gaze is heading for (the program's saccade destination), as the head's.
  const Eigen::Matrix3d R_WE = MinimalRotation(c.X_WE.linear().col(0), c.gaze_destination_W) * c.X_WE.linear();
  Eigen::Isometry3d X_WE = c.X_WE;
  X_WE.linear() = R_WE;
  const double d = options_.ready_distance_m, a = options_.ready_depression_rad;
  const Eigen::Vector3d p_ready_E(d * std::cos(a), options_.ready_lateral_m, -d * std::sin(a));
  MoveToward(s, c.t_s, options_.duration_s, X_WE * p_ready_E, false);
  s.grasp_closed_s = std::numeric_limits<double>::infinity();  // ready means open
  const double e = options_.ready_palm_elevation_rad;
  TurnPalmTo(s, c.t_s, options_.duration_s, R_WE * Eigen::Vector3d(std::cos(e), 0.0, std::sin(e)), Profile::kLatePeak);
}

}  // namespace eyecatch::motor
