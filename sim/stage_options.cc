#include "sim/stage_options.h"

#include <algorithm>

#include "core/units.h"
#include "scenes/ball_flight.h"

namespace eyecatch::sim {

perception::DetectorOptions DetectorOptionsFor(const scenes::Scene& s) {
  perception::DetectorOptions o;
  // What the observer knows: the nominal ball, the ranges trials draw it from, its own sensor.
  const scenes::BallOptions& known = s.known_ball();
  o.ball_color = known.color;
  o.ball_radius_m = known.radius_m;
  o.color_jitter = s.vary.ball_color_jitter;
  if (s.vary.ball_radius_m.size() == 2) o.radius_min_m = s.vary.ball_radius_m[0], o.radius_max_m = s.vary.ball_radius_m[1];
  o.sensor.light_level = s.eye.light_level;
  o.sensor.read_noise_e = s.eye.read_noise_e;
  o.min_blob_px = s.perception.min_blob_px;
  o.fit.prior_sigma = s.perception.coverage_noise;
  o.depth_weber = s.perception.depth_weber;
  o.chroma_tolerance = s.perception.chroma_tolerance;
  o.gate_sigmas = s.perception.gate_sigmas;
  o.binned_radius_px = s.perception.binned_radius_px;
  o.noise_model = s.perception.noise_model;
  o.retinal_motion = o.streak_fit = s.perception.retinal_motion;
  o.faint_streaks = s.perception.faint_streaks;
  o.neural.acuity_rad = s.perception.acuity_arcmin * kArcminToRad;
  o.neural.e2_rad = DegToRad(s.perception.neural_e2_deg);
  o.neural.depth_weber = s.perception.neural_depth_weber;
  o.neural.seed = s.seed;
  if (o.noise_model == NoiseModel::kImage) o.image_acuity_rad = o.neural.acuity_rad;
  return o;
}

perception::StereoOptions StereoOptionsFor(const scenes::Scene& s) {
  perception::StereoOptions o;
  if (s.perception.noise_model == NoiseModel::kNeural) o.acuity_rad = s.perception.stereo_acuity_arcsec * kArcminToRad / 60.0;
  o.seed = s.seed;
  return o;
}

perception::LoomingOptions LoomingOptionsFor(const scenes::Scene& s) {
  perception::LoomingOptions o;
  if (s.perception.noise_model == NoiseModel::kNeural) o.ttc_weber = s.perception.neural_ttc_weber;
  o.seed = s.seed;
  return o;
}

motor::VergenceOptions VergenceOptionsFor(const scenes::Scene& s) {
  motor::VergenceOptions o;
  o.time_constant_s = s.eye.vergence_time_constant_s;
  o.near_m = s.eye.vergence_near_m;
  return o;
}

estimator::TrackerOptions TrackerOptionsFor(const scenes::Scene& s) {
  estimator::TrackerOptions o;
  o.filter = s.estimator.filter;
  o.model = scenes::BallFlight::Model(s.known_ball());  // the observer's internal model: the nominal ball
  o.accel_noise_psd = s.estimator.accel_noise_psd;
  o.initial_velocity_sigma_mps = s.estimator.initial_velocity_sigma_mps;
  o.ukf_alpha = s.estimator.ukf_alpha;
  o.ukf_beta = s.estimator.ukf_beta;
  o.ukf_kappa = s.estimator.ukf_kappa;
  o.update_iterations = s.estimator.update_iterations;
  o.gate_probability = s.estimator.gate_probability;
  o.reacquire_after = s.estimator.reacquire_after;
  o.history_s = s.estimator.history_s;
  return o;
}

estimator::SizePrior SizePriorFor(const scenes::Scene& s) {
  estimator::SizePrior o;
  o.nominal_m = s.known_ball().radius_m;
  if (s.vary.ball_radius_m.size() == 2) o.min_m = s.vary.ball_radius_m[0], o.max_m = s.vary.ball_radius_m[1];
  o.hypotheses = s.estimator.size_hypotheses;
  return o;
}

motor::GazeOptions GazeOptionsFor(const scenes::Scene& s) {
  const scenes::MotorOptions& m = s.motor;
  motor::GazeOptions o;
  o.saccades = m.saccades;
  o.pursuit = m.pursuit;
  o.sigma_threshold_m = m.saccade_sigma_threshold_m;
  o.max_wait_s = m.saccade_max_wait_s;
  o.cycle_s = m.visuomotor_cycle_s;
  o.min_amplitude_rad = DegToRad(m.saccade_min_amplitude_deg);
  o.max_amplitude_rad = DegToRad(m.saccade_max_amplitude_deg);
  o.s_per_rad = m.saccade_ms_per_deg * 1e-3 / kDegToRad;
  o.intercept_s = m.saccade_intercept_ms * 1e-3;
  o.pursuit_gain = m.pursuit_gain;
  o.pursuit_position_gain = m.pursuit_position_gain;
  o.pursuit_max_speed_rad_s = DegToRad(m.pursuit_max_speed_deg_s);
  return o;
}

motor::HeadOptions HeadOptionsFor(const scenes::Scene& s) {
  motor::HeadOptions o;
  o.enabled = s.motor.head;
  o.dead_zone_rad = DegToRad(s.motor.head_dead_zone_deg);
  o.duration_s = s.motor.head_duration_s;
  return o;
}

motor::HandOptions HandOptionsFor(const scenes::Scene& s) {
  const scenes::MotorOptions& m = s.motor;
  motor::HandOptions o;
  o.duration_s = m.hand_duration_s;
  o.ready_depression_rad = DegToRad(m.ready_depression_deg);
  o.ready_distance_m = m.ready_distance_m;
  o.ready_lateral_m = s.character.hand == scenes::Side::kRight ? -0.12 : 0.12;
  o.ready_palm_elevation_rad = DegToRad(m.ready_palm_elevation_deg);
  o.catch_distance_m = m.catch_distance_m;
  o.decision_sigma_m = m.decision_sigma_m;
  o.correction_s = m.visuomotor_cycle_s;
  o.falling_sigmas = m.falling_sigmas;
  o.min_final_duration_s = m.min_final_duration_s;
  o.grasp_duration_s = m.grasp_duration_s;
  return o;
}

ContactOptions ContactOptionsFor(const scenes::Scene& s, double reach_m) {
  const scenes::MotorOptions& m = s.motor;
  ContactOptions o;
  o.capture_radius_m = m.capture_radius_m;
  o.touch_radius_m = std::max(m.touch_radius_m, m.capture_radius_m);
  o.grasp_duration_s = m.grasp_duration_s;
  o.grasp_tolerance_s = m.grasp_tolerance_s;
  o.palm_attack_tolerance_rad = DegToRad(m.palm_attack_tolerance_deg);
  o.reach_m = reach_m;
  return o;
}

}  // namespace eyecatch::sim
