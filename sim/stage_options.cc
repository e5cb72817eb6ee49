#include "sim/stage_options.h"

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
  o.noise_model = s.perception.noise_model;
  o.neural.acuity_rad = s.perception.acuity_arcmin * kArcminToRad;
  o.neural.e2_rad = DegToRad(s.perception.neural_e2_deg);
  o.neural.depth_weber = s.perception.neural_depth_weber;
  o.neural.seed = s.seed;
  if (o.noise_model == NoiseModel::kImage) o.image_acuity_rad = o.neural.acuity_rad;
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

}  // namespace eyecatch::sim
