#pragma once
// Hand: the palm's target position as a superposition of minimum-jerk submovements (Eq. 3), planned in
// two phases.
// - Reactive: with each motor program (shared with the saccades) a submovement toward the ready pose,
//   a point `ready_distance` from the eye, `ready_depression` below the gaze and a little toward the
//   catching hand's side (Eq. 6: b = R_E p_ready + p_E - p~_m).
// - Proactive: every tick the predicted trajectory is intersected with the sphere of preferred catch
//   distance around the head; the decision variable is the uncertainty (root trace of the predicted
//   position covariance) of that interception point. When it falls below the criterion, a final
//   submovement to the interception point, arriving at the predicted time; later programs correct it
//   (new destination minus previous destination) keeping the arrival on the predicted time. When the
//   path does not pierce the sphere, the hand moves toward the path's closest point within reach at no
//   more than 2 m/s.

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "motor/submovement.h"
#include "scenes/scene.h"

namespace eyecatch::motor {

struct HandOptions {
  double duration_s = 0.4;
  double ready_depression_rad = 0.5236;
  double ready_distance_m = 0.45;
  double ready_lateral_m = -0.12;        // along the eye's y (left): negative for the right hand
  double catch_distance_m = 0.6;
  double decision_sigma_m = 0.06;
  double min_final_duration_s = 0.15;
  double max_speed_mps = 2.0;
  double reach_m = 0.72;                 // from the shoulder, torso lean included
  double horizon_s = 1.5;

  static HandOptions FromScene(const scenes::MotorOptions& motor, bool right_hand);
};

enum class HandPhase { kRest, kReactive, kProactive };
const char* HandPhaseName(HandPhase phase);

struct HandSubmovementRecord {
  double onset_s = 0.0;
  double end_s = 0.0;
  bool final = false;  // part of the proactive catch
};

struct HandState {
  SubmovementSequence<3> target;  // palm position, world
  HandPhase phase = HandPhase::kRest;
  double decision_s = std::numeric_limits<double>::quiet_NaN();
  double decision_variable_m = std::numeric_limits<double>::quiet_NaN();  // last evaluated
  std::optional<double> intercept_t_s;
  Eigen::Vector3d intercept_W = Eigen::Vector3d::Zero();
  std::vector<HandSubmovementRecord> log;
};

struct HandContext {
  double t_s = 0.0;
  const std::optional<BallEstimate>* estimate = nullptr;
  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // eye pose now
  Eigen::Vector3d head_centre_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d shoulder_W = Eigen::Vector3d::Zero();
  BallisticParams model;
};

class HandController {
 public:
  explicit HandController(const HandOptions& options) : options_(options) {}

  HandState Initial(const Eigen::Vector3d& palm_W) const;
  // Every tick: evaluates the decision variable; may issue the final submovement.
  void Step(HandState& state, const HandContext& context) const;
  // At a motor program: reactive submovement, or a proactive correction.
  void OnProgram(HandState& state, const HandContext& context) const;
  Eigen::Vector3d Target(const HandState& state, double t) const { return state.target.Position(t); }

 private:
  void MoveToward(HandState& state, double t, double duration, const Eigen::Vector3d& p, bool final) const;
  void ApproachPath(HandState& state, const HandContext& c) const;
  HandOptions options_;
};

}  // namespace eyecatch::motor
