#include "sim/trial_outcome.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/units.h"

namespace eyecatch::sim {

ContactJudge::ContactJudge(const ContactOptions& options) : options_(options) {
  options_.touch_radius_m = std::max(options_.touch_radius_m, options_.capture_radius_m);
}

void ContactJudge::Decide(Outcome outcome, OutcomeReason reason) {
  outcome_ = outcome;
  reason_ = reason;
}

bool ContactJudge::Observe(const ContactSample& s) {
  if (decided()) return false;
  const double d = (s.ball_W - s.palm_W).norm();
  closest_ = std::min(closest_, d);
  closest_to_shoulder_ = std::min(closest_to_shoulder_, (s.ball_W - s.shoulder_W).norm());
  t_.push_back(s.t_s);
  palm_.push_back(s.palm_W);
  ball_.push_back(s.ball_W);

  if (d < options_.touch_radius_m) {
    touching_ = true;
    if (!(d >= contact_d_)) {  // the closest moment of the touch so far (NaN at first)
      contact_t_ = s.t_s;
      contact_d_ = d;
      const Eigen::Vector3d incoming = -(s.ball_v_W - s.palm_v_W);
      contact_attack_ = incoming.norm() > 1e-9 ? std::atan2(s.palm_normal_W.cross(incoming).norm(),
                                                            s.palm_normal_W.dot(incoming))
                                               : 0.0;
    }
  } else if (touching_) {
    Decide(Outcome::kDropped, OutcomeReason::kWrongPlace);  // a glancing touch: it never got into the hand
    return true;
  }
  if (d >= options_.capture_radius_m) return false;

  // In the hand: held if the palm faces the ball and the grasp is closing on it.
  if (contact_attack_ > options_.palm_attack_tolerance_rad) {
    Decide(Outcome::kDropped, OutcomeReason::kPalmTurnedAway);
  } else if (s.t_s < s.grasp_closed_s - options_.grasp_duration_s) {
    Decide(Outcome::kDropped, OutcomeReason::kLate);
  } else if (s.t_s > s.grasp_closed_s + options_.grasp_tolerance_s) {
    Decide(Outcome::kDropped, OutcomeReason::kEarly);
  } else {
    Decide(Outcome::kCaught, OutcomeReason::kNone);
    held_offset_ = s.ball_W - s.palm_W;
  }
  return true;
}

void ContactJudge::Finish() {
  if (decided()) return;
  if (touching_) {
    Decide(Outcome::kDropped, OutcomeReason::kWrongPlace);
    return;
  }
  // Did the palm pass where the ball went, only at the wrong time? The pair closest in time wins.
  double best_dt = std::numeric_limits<double>::infinity();
  const double r2 = options_.capture_radius_m * options_.capture_radius_m;
  for (std::size_t i = 0; i < palm_.size(); ++i) {
    for (std::size_t j = 0; j < ball_.size(); ++j) {
      if ((palm_[i] - ball_[j]).squaredNorm() >= r2) continue;
      const double dt = t_[i] - t_[j];  // > 0: the palm came after the ball
      if (std::abs(dt) < std::abs(best_dt)) best_dt = dt;
    }
  }
  if (std::isfinite(best_dt)) {
    Decide(Outcome::kMissed, best_dt > 0 ? OutcomeReason::kLate : OutcomeReason::kEarly);
  } else if (closest_to_shoulder_ > options_.reach_m + options_.capture_radius_m) {
    Decide(Outcome::kMissed, OutcomeReason::kOutOfReach);
  } else {
    Decide(Outcome::kMissed, OutcomeReason::kWrongPlace);
  }
}

}  // namespace eyecatch::sim
