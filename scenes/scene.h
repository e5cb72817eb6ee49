#pragma once
// The scene: everything one trial needs, as plain option structs with defaults. It is read from YAML
// (scenes/scene_loader.h), where every key has the default written here, unknown keys are errors, and
// numbers are range-checked; the schema in scene_schema.cc is the single list of keys, their ranges and
// their documentation (`eyecatch keys` prints it).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/choices.h"

namespace eyecatch::scenes {

// Which side of the body: the catching hand, and the humanoid's arms (scenes/humanoid.h).
enum class Side { kRight, kLeft };

struct Interval {
  double from_s = 0.0;
  double to_s = 0.0;
  bool Contains(double t) const { return t >= from_s && t < to_s; }
};

struct BallLaunch {
  Eigen::Vector3d position{5.0, 0.2, 1.4};
  // Either a velocity, or a target with a flight time (the ballistic solution is computed).
  std::optional<Eigen::Vector3d> velocity;
  std::optional<Eigen::Vector3d> target;
  double flight_time_s = 1.2;
};

struct BallOptions {
  double radius_m = 0.035;
  Eigen::Vector3d color{1.0, 0.45, 0.05};  // linear RGB
  double drag_coefficient = 0.0;           // Cd; 0 = vacuum
  double mass_kg = 0.057;
  BallLaunch launch;
};

struct CharacterOptions {
  Eigen::Vector3d position{0.0, 0.0, 0.0};  // feet, on the ground
  double yaw_deg = 0.0;                     // 0 = facing +x
  Side hand = Side::kRight;                 // the catching hand
  // Where the eye looks before the throw (the thrower's hand); defaults to the launch position.
  std::optional<Eigen::Vector3d> initial_fixation;
  Eigen::Vector3d shirt_color{0.18, 0.25, 0.45};
  Eigen::Vector3d skin_color{0.45, 0.38, 0.34};
};

struct EyeOptions {
  CameraKind camera = CameraKind::kFoveated;
  int width = 256, height = 256;    // eye.image_size
  int samples_per_pixel = 4;
  bool adaptive_sampling = true;    // all samples only near edges of the one-sample image
  double adaptive_threshold = 16.0;  // sRGB levels between neighbouring one-sample pixels that make an edge
  int smear_samples_per_pixel = 0;   // near the ball moving in the exposure; 0: none (render/eye_renderer.h)
  double fov_deg = 90.0;            // horizontal field of view
  double e2_deg = 2.5;              // foveated: eccentricity at which the pixel size doubles
  double mar0_arcmin = 0.0;         // foveated: central pixel size; 0 = derived from size and fov
  double exposure_s = 0.0;          // shutter time ending at the frame instant; 0 = no motion blur
  int exposure_steps = 5;           // poses sampled over the exposure; motion is piecewise between them
  double light_level = 0.0;         // sensor: photo-electrons at white per frame; 0 = no sensor noise
  double read_noise_e = 2.0;        // sensor: read noise, electrons RMS (with light_level > 0)
  // Two eyes (perception/stereo_depth.h): the dominant eye's frame is the timeline's; the other one,
  // interocular_m away on the head, verges on the dominant eye's line of sight at the depth the
  // vergence controller holds (motor/vergence.h) and adds depth from disparity.
  bool binocular = false;
  double interocular_m = 0.063;     // between the eyes' centres (adults: mean 63 mm, Dodgson 2004)
  Side dominant = Side::kRight;     // whose frame the timeline and eye/ hold
  double vergence_time_constant_s = 0.2;  // first-order lag of vergence on its target depth
  double vergence_near_m = 0.1;     // the nearest point both eyes can converge on
  bool other_eye_whole_frame = false;  // else the other eye is rendered only around its gate's window
};

struct PerceptionOptions {
  double acuity_arcmin = 1.0;       // MAR0 of the modelled observer
  std::vector<Interval> occlusions; // the ball is not visible in these windows
  int min_blob_px = 2;              // less seen coverage (pixels): too_small
  NoiseModel noise_model = NoiseModel::kNeural;  // a person: the report's Eq. 1 on top of the image's
  double coverage_noise = 0.1;      // image: prior noise of one pixel's ball coverage (0..1)
  double depth_weber = 0.002;       // image: floor of the relative depth error
  double chroma_tolerance = 0.07;   // chromaticity distance that still counts as the ball's colour
  double gate_sigmas = 4.0;         // Mahalanobis radius of the gate around the prediction
  double binned_radius_px = 8.0;    // a ball predicted twice this size or more is measured on bins at about it
  double neural_e2_deg = 2.5;       // neural: eccentricity at which the spatial spread doubles
  double neural_depth_weber = 0.05; // neural: depth noise as a fraction of the range
  double stereo_acuity_arcsec = 30.0;  // neural, two eyes: the disparity noise a person adds
  bool retinal_motion = false;      // with an exposure, the ball's streak as a velocity measurement
  bool faint_streaks = false;       // with an exposure, streaks too mixed for the colour test unmixed and measured
  bool looming = false;             // the ball's growth since a frame 50 ms or more before, a measurement
  double neural_ttc_weber = 0.065;  // neural: the looming rate's noise / the rate
  double latency_s = 0.1;           // a measurement of time t reaches the estimator at t + latency_s
  double suppression_before_s = 0.05;  // saccadic suppression: no measurement from frames taken from
  double suppression_after_s = 0.05;   // this long before a saccade's onset to this long after its end
};

struct EstimatorOptions {
  FilterKind filter = FilterKind::kUkf;
  double accel_noise_psd = 0.05;           // m^2/s^3: continuous white acceleration
  double initial_velocity_sigma_mps = 4.0; // velocity prior before the first measurements
  double ukf_alpha = 1.0, ukf_beta = 2.0, ukf_kappa = 0.0;  // scaled sigma points
  int update_iterations = 2;               // 1 = standard UKF/EKF update; more = iterated linearisation
  double gate_probability = 0.999;         // chi-square gate on the NIS (3 dof); 1 = no gate
  int reacquire_after = 5;                 // rejections in a row after which the track restarts
  double history_s = 0.5;                  // how late an out-of-order measurement may still be applied
  int size_hypotheses = 7;                 // vary.ball_radius_m: trackers over the radius's range (1: nominal only)
};

struct MotorOptions {
  bool saccades = true;
  bool pursuit = true;
  bool head = true;
  double saccade_sigma_threshold_m = 0.25;  // the first saccade waits until est_sigma_m is below this
  double saccade_max_wait_s = 0.2;          // ... or this long after the first estimate (latency: 100-300 ms)
  double visuomotor_cycle_s = 0.2;          // saccades, head and hand plans are issued on this cycle
  double saccade_min_amplitude_deg = 1.0;   // smaller gaze errors are left to pursuit
  double saccade_max_amplitude_deg = 60.0;  // targets further away are not chased
  double saccade_ms_per_deg = 2.2;          // main sequence: duration = slope * A + intercept
  double saccade_intercept_ms = 21.0;
  double pursuit_gain = 0.9;                // fraction of the predicted target velocity
  double pursuit_position_gain = 0.0;       // share of the position error removed per update (report: 1)
  double pursuit_max_speed_deg_s = 80.0;
  double oculomotor_range_deg = 45.0;       // eye-in-head limit
  double head_dead_zone_deg = 20.0;         // Eq. (4)
  double head_duration_s = 0.4;
  double hand_duration_s = 0.4;             // reactive hand submovements
  double ready_depression_deg = 30.0;       // the ready pose lies this far below the gaze (Eq. 6)
  double ready_distance_m = 0.45;           // ... at this distance from the eye
  double ready_palm_elevation_deg = 45.0;   // the ready palm faces the way the eye looks, tilted up this much
  double catch_distance_m = 0.6;            // radius of the preferred interception sphere (shoulder centred)
  double decision_sigma_m = 0.06;           // criterion on the interception point's uncertainty
  double falling_sigmas = 1.0;              // ... or the ball seen falling: v_z this many sigmas below 0
  double min_final_duration_s = 0.15;       // the final submovement lasts at least this long
  double capture_radius_m = 0.07;           // ball centre within this of the palm centre: in the hand
  double touch_radius_m = 0.11;             // ball centre within this of the palm centre: it touches the hand
  double grasp_duration_s = 0.15;           // the grasp closes over this, ending with the last submovement
  double grasp_tolerance_s = 0.05;          // a ball arriving this long after the grasp shut is still held
  double palm_attack_tolerance_deg = 60.0;  // the palm normal within this of the incoming ball: it faces it
  double ik_damping = 0.02;
  double ik_blend = 0.5;                    // share of the new IK solution against the previous posture
};

struct SimOptions {
  double dt_before_pursuit_s = 0.01;  // the report's 10 ms steps over the catch-up saccades (and before pursuit)
  double dt_pursuit_s = 0.02;         // and 20 ms once pursuit runs
  double after_catch_s = 0.2;         // the trial goes on this long after the catch
};

struct LightOptions {
  Eigen::Vector3d sun_direction{-0.35, 0.45, 0.82};  // towards the sun (normalised on load)
  double sun_intensity = 0.75;
  double ambient = 0.2;
};

struct ThirdPersonOptions {
  Eigen::Vector3d position{2.2, -3.4, 2.0};
  Eigen::Vector3d look_at{1.6, 0.0, 1.3};
  double fov_deg = 60.0;
  int width = 480, height = 320;  // third_person.image_size
  int samples_per_pixel = 1;
};

// A static sphere in the world, e.g. a ball-coloured distractor the gate must reject.
struct Distractor {
  Eigen::Vector3d position{3.0, 1.0, 1.5};
  double radius_m = 0.035;
  Eigen::Vector3d color{1.0, 0.45, 0.05};  // linear RGB
};

// The static world's look (render/internal/textures.h): the procedural ground tiles and wall bricks
// keep their pattern, these scale its colours and size. The defaults are the textures as they are.
// The schema's ranges, which vary.* clamps its draws to.
inline constexpr double kMaxWorldColor = 2.0;  // the brightest mortar then has albedo 1
inline constexpr double kMinTextureScale = 0.1, kMaxTextureScale = 10.0;
struct WorldOptions {
  std::vector<Distractor> distractors;
  Eigen::Vector3d ground_color{1.0, 1.0, 1.0};  // linear RGB multiplier of the ground's albedo
  Eigen::Vector3d wall_color{1.0, 1.0, 1.0};    // linear RGB multiplier of the walls' albedo (bricks and mortar)
  double texture_scale = 1.0;                   // size of tiles, grain and bricks: 2 = twice as large
};

// Trial-to-trial variation for batches, sweeps and datasets (scenes/trial_variation.h): each trial
// draws its throw, ball, light and world look uniformly from these ranges around the scene's values. Zero
// half-widths and empty ranges mean no variation.
struct VaryOptions {
  Eigen::Vector3d launch_offset_m = Eigen::Vector3d::Zero();  // half-widths around ball.launch.position
  Eigen::Vector3d target_offset_m = Eigen::Vector3d::Zero();  // half-widths around the target
  std::vector<double> flight_time_s;     // [min, max] or empty
  std::vector<double> ball_radius_m;     // [min, max] or empty
  double ball_color_jitter = 0.0;        // +- on each linear channel
  std::vector<double> sun_intensity;     // [min, max] or empty
  std::vector<double> ambient;           // [min, max] or empty
  double sun_azimuth_deg = 0.0;          // +- rotation of the sun about the vertical
  double ground_color_jitter = 0.0;      // +- on each channel of world.ground_color
  double wall_color_jitter = 0.0;        // +- on each channel of world.wall_color
  std::vector<double> texture_scale;     // [min, max] of world.texture_scale or empty
};

struct OutputOptions {
  bool eye_frames = true;  // DIR/eye/*.png
  bool video = true;       // DIR/view.mp4
  bool plots = true;       // DIR/*.png plots (needs /usr/bin/python3 with matplotlib)
};

struct Scene {
  std::string source = "<built-in>";  // the file it came from, for messages
  std::vector<std::string> derived;   // keys whose values the loader derived (echoed as comments)
  std::string name = "default";
  std::uint64_t seed = 1;
  double duration_s = 2.5;
  BallOptions ball;
  // The ball the observer expects: the scene's own values, which VaryScene keeps here when it draws a
  // trial's ball (ball is then that trial's truth; the ranges stay in vary). Unset: ball is nominal.
  std::optional<BallOptions> nominal_ball;
  const BallOptions& known_ball() const { return nominal_ball ? *nominal_ball : ball; }
  CharacterOptions character;
  EyeOptions eye;
  PerceptionOptions perception;
  EstimatorOptions estimator;
  MotorOptions motor;
  SimOptions sim;
  LightOptions light;
  ThirdPersonOptions third_person;
  WorldOptions world;
  VaryOptions vary;
  OutputOptions output;
};

}  // namespace eyecatch::scenes

namespace eyecatch {
template <>
struct ChoiceNames<scenes::Side> {
  static constexpr std::array<std::string_view, 2> kNames{"right", "left"};
};
}  // namespace eyecatch
