#pragma once
// Gaze: where the eye looks, as world azimuth and elevation (core/rotation.h), driven by the estimate.
//
// - The visuomotor cycle: motor programs fire every `cycle_s` (~200 ms, the typical interval between
//   consecutive saccades); the first one waits until the estimate's position uncertainty est_sigma_m
//   falls below `sigma_threshold_m` (the brain suppresses the initial saccade until the target's
//   position is significant), or at the latest `max_wait_s` after the first estimate (a saccade's
//   latency, 100-300 ms: an estimate that stays uncertain must still be looked at). Head and hand
//   plans are issued with the same programs (shared program).
// - Programs fire on the cycle whether or not they hold a saccade, so head and hand are re-planned at
//   every visuomotor update. A program's saccade: if the gaze error to the predicted target exceeds
//   `min_amplitude` (and is below `max_amplitude`), a minimum-jerk submovement (Eq. 2, 3) of amplitude
//   A toward where the target will be at the saccade's end, lasting the main sequence
//   D = slope A + intercept (~2.2 ms/deg + 21 ms). Without one, the program's gaze destination is where
//   pursuit carries the gaze by the next program.
// - Pursuit: once the first saccade has landed, every `pursuit_update_s` (Delta t = 20 ms) the gaze
//   velocity is set toward the internal model's prediction p^ of the target at the next update,
//     v = k_v (p^(t + Dt) - p^(t)) / Dt + k_p (p^(t) - g(t)) / Dt,
//   capped at `pursuit_max_speed`. The report's v = (p^(t + Dt) - g(t)) / Dt is k_v = k_p = 1; the
//   default is velocity matching with gain below 1 (k_v = 0.9, k_p = 0), the physiological pursuit
//   whose growing position error the catch-up saccades correct.
// gaze(t) = gaze_0 + sum of saccade submovements (t) + integral of the pursuit velocity.

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "core/units.h"
#include "motor/submovement.h"

namespace eyecatch::motor {

struct GazeOptions {
  bool saccades = true;
  bool pursuit = true;
  double sigma_threshold_m = 0.25;
  double max_wait_s = 0.2;  // the first program fires at the latest this long after the first estimate
  double cycle_s = 0.2;
  double min_amplitude_rad = DegToRad(1.0);
  double max_amplitude_rad = DegToRad(60.0);
  double s_per_rad = 2.2e-3 * 57.29577951308232;  // main sequence slope
  double intercept_s = 0.021;
  double pursuit_gain = 0.9;           // k_v
  double pursuit_position_gain = 0.0;  // k_p
  double pursuit_max_speed_rad_s = DegToRad(80.0);
  double pursuit_update_s = 0.02;
};

struct SaccadeRecord {
  double onset_s = 0.0;
  double end_s = 0.0;
  double amplitude_rad = 0.0;
};

// A motor program that fired at t_s: what the gaze does, for head and hand to follow.
struct MotorProgram {
  double t_s = 0.0;
  std::optional<SaccadeRecord> saccade;
  Eigen::Vector2d gaze_destination{0, 0};  // (az, el) the gaze is heading for
};

struct GazeState {
  SubmovementSequence<2> saccades;
  Eigen::Vector2d pursuit_offset{0, 0};    // pursuit displacement up to pursuit_since_s
  Eigen::Vector2d pursuit_velocity{0, 0};  // rad/s since pursuit_since_s
  double pursuit_since_s = 0.0;
  bool started = false;                    // the first motor program has fired
  double first_estimate_s = std::numeric_limits<double>::infinity();  // when an estimate first came
  bool pursuing = false;
  double next_program_s = std::numeric_limits<double>::infinity();
  std::vector<SaccadeRecord> saccade_log;
};

class GazeController {
 public:
  explicit GazeController(const GazeOptions& options) : options_(options) {}

  GazeState Initial(const Eigen::Vector2d& gaze_az_el) const;
  Eigen::Vector2d Gaze(const GazeState& state, double t) const;
  bool InSaccade(const GazeState& state, double t) const { return state.saccades.Moving(t); }
  // True once pursuit is running at t (the loop then steps every 20 ms instead of 10).
  bool PursuitBegun(const GazeState& state, double t) const {
    return state.pursuing && t >= state.pursuit_since_s - 1e-9;
  }

  // One tick at time t: updates pursuit and fires a motor program when one is due. `p_WEye` is the
  // eye's position (directions are taken from it); `model` the internal model used to predict.
  std::optional<MotorProgram> Step(GazeState& state, double t, const std::optional<BallEstimate>& estimate,
                                   const Eigen::Vector3d& p_WEye, const BallisticParams& model) const;

 private:
  // Direction (az, el) to the estimate predicted to time t, seen from p_WEye.
  Eigen::Vector2d TargetAt(const BallEstimate& e, double t, const Eigen::Vector3d& p_WEye,
                           const BallisticParams& model) const;
  Eigen::Vector2d GazeWithoutNewSaccade(const GazeState& state, double t) const;
  GazeOptions options_;
};

}  // namespace eyecatch::motor
