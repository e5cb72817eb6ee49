#pragma once
// Hand: the palm's target position as a superposition of minimum-jerk submovements (Eq. 3), its
// orientation as rotation submovements (motor/rotation_submovement.h), and the grasp, planned in two
// phases.
// - Reactive: with each motor program (shared with the saccades) a submovement toward the ready pose,
//   a point `ready_distance` from the eye, `ready_depression` below the gaze and a little toward the
//   catching hand's side (Eq. 6: b = R_E p_ready + p_E - p~_m), in the eye frame the program's saccade
//   lands in (where the gaze is heading, as the head uses). The hand turns with the same program toward
//   its ready orientation, the palm facing the way the eye looks, tilted `ready_palm_elevation` up from
//   the visual axis (a ball is caught from above and in front), by the smallest rotation from the
//   previous destination, with the late-peaked bell of motor/submovement.h.
// - Proactive: every tick the predicted trajectory is met with the arm's workspace
//   (motor/interception.h: the preferred sphere of `catch_distance` around the shoulder, or the
//   path's closest point within `reach`); the decision variable is the uncertainty (root trace of the
//   predicted position covariance) of that interception point. The decision comes when it falls below
//   the criterion; when the ball is seen falling, its estimated vertical velocity `falling_sigmas` of
//   its own sigma below zero (people start the final movement just after the apex, Amazeen et al.
//   2001: a criterion that follows the observer's noise); or, past the estimated apex, at the latest
//   start: when the time left to the interception is what the final movement needs (minimum jerk at
//   `max_speed`, at least `min_final_duration`) plus one visuomotor cycle for a correction. Then a final submovement to the interception point, arriving at the
//   predicted time; every later program corrects it (new destination minus previous destination),
//   keeping the arrival on the predicted time. With each the palm turns by the smallest rotation onto
//   -v, v the ball's predicted velocity there (a 90 degree angle of attack), and the grasp closes over
//   the last `grasp_duration` of the last submovement (a minimum-jerk closure ending at the arrival).
// - When the path never comes within reach (past the apex), the hand moves toward the path's closest
//   point within reach at no more than 2 m/s (minimum-jerk peak speed 1.875 D / T).

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "core/units.h"
#include "motor/rotation_submovement.h"
#include "motor/submovement.h"

namespace eyecatch::motor {

struct Interception;  // motor/interception.h

struct HandOptions {
  double duration_s = 0.4;
  double ready_depression_rad = DegToRad(30.0);
  double ready_distance_m = 0.45;
  double ready_lateral_m = -0.12;        // along the eye's y (left): negative for the right hand
  double ready_palm_elevation_rad = DegToRad(45.0);  // the ready palm normal, above the visual axis
  double catch_distance_m = 0.6;         // preferred interception sphere, around the shoulder
  double decision_sigma_m = 0.06;
  double falling_sigmas = 1.0;           // decide once the estimated v_z is this many sigmas below 0
  double correction_s = 0.2;             // one visuomotor cycle: the final movement leaves time for it
  double min_final_duration_s = 0.15;
  double max_speed_mps = 2.0;
  double reach_m = 0.72;                 // from the shoulder, torso lean included
  double horizon_s = 1.5;
  double grasp_duration_s = 0.15;        // the closure at the end of the last submovement
};

// The controller's phase; the loop logs it, with holding once the ball is caught (sim::HandPhase).
enum class HandPhase { kRest, kReactive, kProactive };

struct HandSubmovementRecord {
  double onset_s = 0.0;
  double end_s = 0.0;
  bool final = false;  // part of the proactive catch
  Eigen::Vector3d b_W = Eigen::Vector3d::Zero();  // Eq. (3)'s vector: new minus previous destination
};

struct HandState {
  SubmovementSequence<3> target;     // palm position, world
  RotationSubmovementSequence R_WH;  // hand orientation, world (palm normal = R_WH x)
  HandPhase phase = HandPhase::kRest;
  double decision_s = std::numeric_limits<double>::quiet_NaN();
  double decision_variable_m = std::numeric_limits<double>::quiet_NaN();  // last evaluated
  std::optional<double> intercept_t_s;
  Eigen::Vector3d intercept_W = Eigen::Vector3d::Zero();
  double grasp_closed_s = std::numeric_limits<double>::infinity();  // the grasp is shut from then on
  std::vector<HandSubmovementRecord> log;
};

struct HandContext {
  double t_s = 0.0;
  const std::optional<BallEstimate>* estimate = nullptr;
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // eye pose now
  Eigen::Vector3d gaze_destination_W = Eigen::Vector3d::UnitX();  // where the program sends the gaze (unit)
  Eigen::Vector3d shoulder_W = Eigen::Vector3d::Zero();
  BallisticParams model;
};

class HandController {
 public:
  explicit HandController(const HandOptions& options) : options_(options) {}

  HandState Initial(const Eigen::Vector3d& palm_W, const Eigen::Matrix3d& R_WH) const;
  // Every tick: evaluates the decision variable; may issue the final submovement.
  void Step(HandState& state, const HandContext& context) const;
  // At a motor program: reactive submovement, or a proactive correction.
  void OnProgram(HandState& state, const HandContext& context) const;

  Eigen::Vector3d Target(const HandState& state, double t) const { return state.target.Position(t); }
  Eigen::Vector3d PalmNormal(const HandState& state, double t) const {
    return state.R_WH.Orientation(t) * Eigen::Vector3d::UnitX();
  }
  // 0 open .. 1 closed.
  double Grasp(const HandState& state, double t) const;
  const HandOptions& options() const { return options_; }

 private:
  void MoveToward(HandState& state, double t, double duration, const Eigen::Vector3d& p, bool final) const;
  void TurnPalmTo(HandState& state, double t, double duration, const Eigen::Vector3d& normal_W, Profile profile) const;
  void Final(HandState& state, double t, const Interception& hit) const;
  void ApproachPath(HandState& state, const HandContext& c) const;
  std::optional<Interception> Intercept(const HandState& state, const HandContext& c) const;
  double TimeNeeded(const HandState& state, const HandContext& c, const Interception& hit) const;
  HandOptions options_;
};

}  // namespace eyecatch::motor
