#include "motor/gaze_controller.h"

#include <cmath>

#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::motor {

namespace {
// a - b with the azimuth difference wrapped.
Eigen::Vector2d AngleDiff(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {WrapAngle(a.x() - b.x()), a.y() - b.y()};
}
// Angular length of a small (az, el) displacement at elevation el.
double AngularNorm(const Eigen::Vector2d& d, double el) { return std::hypot(d.x() * std::cos(el), d.y()); }
}  // namespace

GazeState GazeController::Initial(const Eigen::Vector2d& gaze) const {
  GazeState s;
  s.saccades = SubmovementSequence<2>(gaze);
  return s;
}

Eigen::Vector2d GazeController::GazeWithoutNewSaccade(const GazeState& s, double t) const {
  return s.saccades.Position(t) + s.pursuit_offset + s.pursuit_velocity * (t - s.pursuit_since_s);
}

Eigen::Vector2d GazeController::Gaze(const GazeState& s, double t) const { return GazeWithoutNewSaccade(s, t); }

Eigen::Vector2d GazeController::TargetAt(const BallEstimate& e, double t, const Eigen::Vector3d& p_WEye,
                                         const BallisticParams& model) const {
  const Eigen::Vector3d p = PredictEstimate(e, t, model).p_W();
  return AzElFromDirection(p - p_WEye);
}

std::optional<MotorProgram> GazeController::Step(GazeState& s, double t, const std::optional<BallEstimate>& estimate,
                                                 const Eigen::Vector3d& p_WEye, const BallisticParams& model) const {
  if (!estimate) return std::nullopt;
  const BallEstimate& e = *estimate;

  // Pursuit: velocity matching on its own 20 ms clock.
  if (s.pursuing && options_.pursuit && t - s.pursuit_since_s >= options_.pursuit_update_s - 1e-9) {
    s.pursuit_offset += s.pursuit_velocity * (t - s.pursuit_since_s);
    s.pursuit_since_s = t;
    const double h = options_.pursuit_update_s;
    const Eigen::Vector2d target_now = TargetAt(e, t, p_WEye, model);
    const Eigen::Vector2d omega = AngleDiff(TargetAt(e, t + h, p_WEye, model), target_now) / h;
    Eigen::Vector2d v = options_.pursuit_gain * omega;
    if (options_.pursuit_position_gain != 0.0) {
      // The error left once any saccade under way has landed.
      const Eigen::Vector2d landed = s.saccades.destination() + s.pursuit_offset;
      v += options_.pursuit_position_gain * AngleDiff(target_now, landed) / h;
    }
    const double el = Gaze(s, t).y();
    const double speed = AngularNorm(v, el);
    if (speed > options_.pursuit_max_speed_rad_s) v *= options_.pursuit_max_speed_rad_s / speed;
    s.pursuit_velocity = v;
  }

  // Motor programs on the visuomotor cycle. The first waits until the position is certain enough, but
  // no longer than a saccade's latency: an estimate that stays uncertain (dim light, a far ball) must
  // still be looked at, or the ball leaves the fovea for good.
  if (!std::isfinite(s.first_estimate_s)) s.first_estimate_s = t;
  const bool waited = t - s.first_estimate_s >= options_.max_wait_s - 1e-9;
  if (!s.started && e.PositionSigma() >= options_.sigma_threshold_m && !waited) return std::nullopt;
  if (s.started && (t < s.next_program_s - 1e-9 || s.saccades.Moving(t))) return std::nullopt;

  MotorProgram program;
  program.t_s = t;
  // Without a saccade the gaze is where pursuit carries it by the next program.
  program.gaze_destination = GazeWithoutNewSaccade(s, t + options_.cycle_s);
  if (options_.saccades) {
    // Duration and target depend on each other through the main sequence: a few fixed-point rounds.
    double duration = options_.intercept_s;
    Eigen::Vector2d error{0, 0};
    const double el = GazeWithoutNewSaccade(s, t).y();
    for (int it = 0; it < 4; ++it) {
      error = AngleDiff(TargetAt(e, t + duration, p_WEye, model), GazeWithoutNewSaccade(s, t + duration));
      duration = options_.intercept_s + options_.s_per_rad * AngularNorm(error, el);
    }
    const double amplitude = AngularNorm(error, el);
    // A small error is left to pursuit, a huge one (the target out of reach of the eyes) is not chased;
    // the program fires all the same, so head and hand are re-planned at every visuomotor update.
    if (amplitude >= options_.min_amplitude_rad && amplitude <= options_.max_amplitude_rad) {
      s.saccades.MoveTo(t, duration, s.saccades.destination() + error);
      SaccadeRecord rec{t, t + duration, amplitude};
      s.saccade_log.push_back(rec);
      program.saccade = rec;
      program.gaze_destination = GazeWithoutNewSaccade(s, t + duration);
    }
  }
  s.started = true;
  s.next_program_s = t + options_.cycle_s;
  if (!s.pursuing && options_.pursuit) {
    // Pursuit starts once the first saccade lands (at once without saccades).
    s.pursuing = true;
    s.pursuit_offset += s.pursuit_velocity * (t - s.pursuit_since_s);
    s.pursuit_since_s = program.saccade ? program.saccade->end_s : t;
    s.pursuit_velocity.setZero();
  }
  return program;
}

}  // namespace eyecatch::motor
