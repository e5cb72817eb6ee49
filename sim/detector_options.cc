#include "sim/detector_options.h"

#include "core/units.h"

namespace eyecatch::sim {

perception::DetectorOptions DetectorOptionsFrom(const scenes::Scene& s) {
  perception::DetectorOptions o;
  o.ball_color = s.ball.color;
  o.ball_radius_m = s.ball.radius_m;
  o.min_blob_px = s.perception.min_blob_px;
  o.fit.prior_sigma = s.perception.coverage_noise;
  o.depth_weber = s.perception.depth_weber;
  o.chroma_tolerance = s.perception.chroma_tolerance;
  o.gate_sigmas = s.perception.gate_sigmas;
  o.noise_model = s.perception.noise_model == "neural" ? perception::NoiseModel::kNeural : perception::NoiseModel::kImage;
  o.neural.acuity_rad = s.perception.acuity_arcmin * kArcminToRad;
  o.neural.e2_rad = DegToRad(s.perception.neural_e2_deg);
  o.neural.depth_weber = s.perception.neural_depth_weber;
  o.neural.seed = s.seed;
  return o;
}

}  // namespace eyecatch::sim
