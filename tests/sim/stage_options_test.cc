// sim/stage_options.h is the one place a scene becomes the stages' options. Each stage's options
// struct also has defaults (for the stages' own tests and tools): they must be what the scene's
// defaults (scenes/scene.h) make, or a stage run on its own and the same stage in the loop would
// differ (the saccade threshold was once 0.25 m in one and 0.1 m in the other).

#include "sim/stage_options.h"

#include <gtest/gtest.h>

namespace eyecatch::sim {
namespace {

const scenes::Scene kDefaults{};

TEST(StageOptions, GazeDefaultsAreTheScenes) {
  const motor::GazeOptions a{}, b = GazeOptionsFor(kDefaults);
  EXPECT_EQ(a.saccades, b.saccades);
  EXPECT_EQ(a.pursuit, b.pursuit);
  EXPECT_DOUBLE_EQ(a.sigma_threshold_m, b.sigma_threshold_m);
  EXPECT_DOUBLE_EQ(a.max_wait_s, b.max_wait_s);
  EXPECT_DOUBLE_EQ(a.cycle_s, b.cycle_s);
  EXPECT_DOUBLE_EQ(a.min_amplitude_rad, b.min_amplitude_rad);
  EXPECT_DOUBLE_EQ(a.max_amplitude_rad, b.max_amplitude_rad);
  EXPECT_DOUBLE_EQ(a.s_per_rad, b.s_per_rad);
  EXPECT_DOUBLE_EQ(a.intercept_s, b.intercept_s);
  EXPECT_DOUBLE_EQ(a.pursuit_gain, b.pursuit_gain);
  EXPECT_DOUBLE_EQ(a.pursuit_position_gain, b.pursuit_position_gain);
  EXPECT_DOUBLE_EQ(a.pursuit_max_speed_rad_s, b.pursuit_max_speed_rad_s);
}

TEST(StageOptions, HeadDefaultsAreTheScenes) {
  const motor::HeadOptions a{}, b = HeadOptionsFor(kDefaults);
  EXPECT_EQ(a.enabled, b.enabled);
  EXPECT_DOUBLE_EQ(a.dead_zone_rad, b.dead_zone_rad);
  EXPECT_DOUBLE_EQ(a.duration_s, b.duration_s);
}

TEST(StageOptions, HandDefaultsAreTheScenes) {
  const motor::HandOptions a{}, b = HandOptionsFor(kDefaults);
  EXPECT_DOUBLE_EQ(a.duration_s, b.duration_s);
  EXPECT_DOUBLE_EQ(a.ready_depression_rad, b.ready_depression_rad);
  EXPECT_DOUBLE_EQ(a.ready_distance_m, b.ready_distance_m);
  EXPECT_DOUBLE_EQ(a.ready_lateral_m, b.ready_lateral_m);  // the right hand, as the scene's
  EXPECT_DOUBLE_EQ(a.ready_palm_elevation_rad, b.ready_palm_elevation_rad);
  EXPECT_DOUBLE_EQ(a.catch_distance_m, b.catch_distance_m);
  EXPECT_DOUBLE_EQ(a.decision_sigma_m, b.decision_sigma_m);
  EXPECT_DOUBLE_EQ(a.falling_sigmas, b.falling_sigmas);
  EXPECT_DOUBLE_EQ(a.correction_s, b.correction_s);
  EXPECT_DOUBLE_EQ(a.min_final_duration_s, b.min_final_duration_s);
  EXPECT_DOUBLE_EQ(a.grasp_duration_s, b.grasp_duration_s);
  scenes::Scene left = kDefaults;
  left.character.hand = scenes::Side::kLeft;
  EXPECT_DOUBLE_EQ(HandOptionsFor(left).ready_lateral_m, -a.ready_lateral_m);  // mirrored
}

TEST(StageOptions, ContactDefaultsAreTheScenes) {
  const ContactOptions a{}, b = ContactOptionsFor(kDefaults, a.reach_m);
  EXPECT_DOUBLE_EQ(a.capture_radius_m, b.capture_radius_m);
  EXPECT_DOUBLE_EQ(a.touch_radius_m, b.touch_radius_m);
  EXPECT_DOUBLE_EQ(a.grasp_duration_s, b.grasp_duration_s);
  EXPECT_DOUBLE_EQ(a.grasp_tolerance_s, b.grasp_tolerance_s);
  EXPECT_DOUBLE_EQ(a.palm_attack_tolerance_rad, b.palm_attack_tolerance_rad);
  EXPECT_DOUBLE_EQ(motor::HandOptions{}.reach_m, a.reach_m);
}

TEST(StageOptions, DetectorDefaultsAreTheScenes) {
  const perception::DetectorOptions a{}, b = DetectorOptionsFor(kDefaults);
  EXPECT_EQ(a.min_blob_px, b.min_blob_px);
  EXPECT_DOUBLE_EQ(a.chroma_tolerance, b.chroma_tolerance);
  EXPECT_DOUBLE_EQ(a.gate_sigmas, b.gate_sigmas);
  EXPECT_DOUBLE_EQ(a.binned_radius_px, b.binned_radius_px);
  EXPECT_DOUBLE_EQ(a.depth_weber, b.depth_weber);
  EXPECT_DOUBLE_EQ(a.fit.prior_sigma, b.fit.prior_sigma);
  EXPECT_DOUBLE_EQ(a.ball_radius_m, b.ball_radius_m);
  EXPECT_DOUBLE_EQ(a.neural.depth_weber, b.neural.depth_weber);
  EXPECT_DOUBLE_EQ(a.neural.e2_rad, b.neural.e2_rad);
  EXPECT_DOUBLE_EQ(a.neural.acuity_rad, b.neural.acuity_rad);
  // On its own the detector reports what the image shows; the scene's observer is a person's.
  EXPECT_EQ(a.noise_model, NoiseModel::kImage);
  EXPECT_EQ(b.noise_model, NoiseModel::kNeural);
}

TEST(StageOptions, TrackerDefaultsAreTheScenes) {
  const estimator::TrackerOptions a{}, b = TrackerOptionsFor(kDefaults);
  EXPECT_EQ(a.filter, b.filter);
  EXPECT_DOUBLE_EQ(a.accel_noise_psd, b.accel_noise_psd);
  EXPECT_DOUBLE_EQ(a.initial_velocity_sigma_mps, b.initial_velocity_sigma_mps);
  EXPECT_DOUBLE_EQ(a.ukf_alpha, b.ukf_alpha);
  EXPECT_DOUBLE_EQ(a.ukf_beta, b.ukf_beta);
  EXPECT_DOUBLE_EQ(a.ukf_kappa, b.ukf_kappa);
  EXPECT_EQ(a.update_iterations, b.update_iterations);
  EXPECT_DOUBLE_EQ(a.gate_probability, b.gate_probability);
  EXPECT_EQ(a.reacquire_after, b.reacquire_after);
  EXPECT_DOUBLE_EQ(a.history_s, b.history_s);
}

}  // namespace
}  // namespace eyecatch::sim
