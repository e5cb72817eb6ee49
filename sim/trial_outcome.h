#pragma once
// How a trial ends, scored against the truth (this is sim: nothing upstream of it sees the judge).
//
// The judge watches the palm (centre, normal, velocity) and the true ball on the loop's contact
// sub-steps:
// - the ball touches the hand when its centre comes within `touch_radius` of the palm centre: that is
//   the contact time and the hand-ball distance at contact;
// - it is in the hand when it comes within `capture_radius`. It is then held (caught) when the palm
//   faces it, the palm normal within `palm_attack_tolerance` of the direction the ball comes from
//   relative to the palm (-v_rel; 0 is the report's 90 degree angle of attack), and the grasp is
//   closing: contact between the start of the closure and `grasp_tolerance` after it shut. Otherwise
//   it is touched but dropped: palm_turned_away; late (the closure had not begun: the hand was still
//   on its way, or never decided); early (the hand had already shut);
// - a touch that never gets into the hand is dropped as wrong_place (a glancing touch).
// - Without a touch by the end the ball is missed: late or early when the palm passed within the
//   capture radius of a point of the ball's path, but after (before) the ball was there; out_of_reach
//   when the path never came within the arm's reach of the shoulder; wrong_place otherwise.

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/choice.h"
#include "core/units.h"

namespace eyecatch::sim {

struct ContactOptions {
  double capture_radius_m = 0.07;
  double touch_radius_m = 0.11;  // at least the capture radius
  double grasp_duration_s = 0.15;
  double grasp_tolerance_s = 0.05;
  double palm_attack_tolerance_rad = DegToRad(60.0);
  double reach_m = 0.72;
};

// One instant of a contact sub-step.
struct ContactSample {
  double t_s = 0.0;
  Eigen::Vector3d palm_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_normal_W = Eigen::Vector3d::UnitX();
  Eigen::Vector3d palm_v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d ball_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d ball_v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d shoulder_W = Eigen::Vector3d::Zero();
  double grasp_closed_s = std::numeric_limits<double>::infinity();  // when the planned grasp shuts
};

// A trial's end. The judge decides caught, dropped or missed; the loop's numerical guards
// (sim/closed_loop.h) end a trial as numerical_failure.
enum class Outcome { kRunning, kCaught, kDropped, kMissed, kNumericalFailure };
// Why a ball was dropped or missed (the header's list); none when caught or still running.
enum class OutcomeReason { kNone, kLate, kEarly, kWrongPlace, kPalmTurnedAway, kOutOfReach };

class ContactJudge {
 public:
  explicit ContactJudge(const ContactOptions& options);

  // Feeds one sample (in time order); returns true when it decides the outcome (caught or dropped).
  bool Observe(const ContactSample& s);
  // At the end of the trial: a ball never touched is missed, with its reason.
  void Finish();

  Outcome outcome() const { return outcome_; }
  OutcomeReason reason() const { return reason_; }
  bool decided() const { return outcome_ != Outcome::kRunning; }
  double contact_time_s() const { return contact_t_; }
  double contact_distance_m() const { return contact_d_; }
  // Angle between the palm normal and the incoming ball at contact (0 = a 90 degree angle of attack).
  double contact_attack_error_rad() const { return contact_attack_; }
  double closest_m() const { return closest_; }
  // The held ball's offset from the palm centre (world) when caught.
  const Eigen::Vector3d& held_offset_W() const { return held_offset_; }

 private:
  void Decide(Outcome outcome, OutcomeReason reason);

  ContactOptions options_;
  Outcome outcome_ = Outcome::kRunning;
  OutcomeReason reason_ = OutcomeReason::kNone;
  double contact_t_ = std::numeric_limits<double>::quiet_NaN();
  double contact_d_ = std::numeric_limits<double>::quiet_NaN();
  double contact_attack_ = std::numeric_limits<double>::quiet_NaN();
  double closest_ = std::numeric_limits<double>::infinity();
  double closest_to_shoulder_ = std::numeric_limits<double>::infinity();
  bool touching_ = false;
  Eigen::Vector3d held_offset_ = Eigen::Vector3d::Zero();
  // The paths, for the reason of a miss.
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> palm_, ball_;
};

}  // namespace eyecatch::sim

namespace eyecatch {
template <>
struct ChoiceNames<sim::Outcome> {
  static constexpr std::array<std::string_view, 5> kNames{"running", "caught", "touched_but_dropped", "missed",
                                                          "numerical_failure"};
};
template <>
struct ChoiceNames<sim::OutcomeReason> {
  static constexpr std::array<std::string_view, 6> kNames{"", "late", "early", "wrong_place", "palm_turned_away",
                                                          "out_of_reach"};
};
}  // namespace eyecatch
