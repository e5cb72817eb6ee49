// Every scene key, section by section (the order of `eyecatch keys` and of a saved scene): its type
// and range, documentation and the Scene field it binds (key_kinds.h builds each entry).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenes/internal/key_kinds.h"
#include "scenes/internal/scene_schema.h"

namespace eyecatch::scenes::internal {
namespace {

// The scene's top level and the ball.
void BallKeys(std::vector<KeyEntry>* k) {
  // Top level.
  k->push_back(Text("name", "scene name, for reports", [](Scene& s) -> std::string& { return s.name; }));
  k->push_back(Integer("seed", 0, 9007199254740991L, "all randomness derives from it",
                      [](Scene& s) -> std::uint64_t& { return s.seed; }));
  k->push_back(Number("duration_s", Closed(0.1, 60.0), "simulated time limit",
                     [](Scene& s) -> double& { return s.duration_s; }));
  // Ball.
  k->push_back(Number("ball.radius_m", Closed(0.005, 0.5), "ball radius; perception knows it (depth from size)",
                     [](Scene& s) -> double& { return s.ball.radius_m; }));
  k->push_back(Vec3("ball.color", Closed(0.0, 1.0), "linear RGB 0..1; perception knows it",
                   [](Scene& s) -> Eigen::Vector3d& { return s.ball.color; }));
  k->push_back(Number("ball.drag_coefficient", Closed(0.0, 2.0), "quadratic drag coefficient Cd; 0 = no drag",
                     [](Scene& s) -> double& { return s.ball.drag_coefficient; }));
  k->push_back(Number("ball.mass_kg", Closed(0.001, 10.0), "ball mass (with drag)",
                     [](Scene& s) -> double& { return s.ball.mass_kg; }));
  k->push_back(Vec3("ball.launch.position", Closed(-100.0, 100.0), "release point, world frame (m)",
                   [](Scene& s) -> Eigen::Vector3d& { return s.ball.launch.position; }));
  k->push_back(OptionalVec3("ball.launch.velocity", Closed(-50.0, 50.0),
                           "release velocity (m/s); or give target and flight_time_s",
                           [](Scene& s) -> std::optional<Eigen::Vector3d>& { return s.ball.launch.velocity; }));
  k->push_back(OptionalVec3("ball.launch.target", Closed(-100.0, 100.0),
                           "point the ball passes flight_time_s after release (m)",
                           [](Scene& s) -> std::optional<Eigen::Vector3d>& { return s.ball.launch.target; }));
  k->push_back(Number("ball.launch.flight_time_s", Closed(0.1, 10.0), "time from release to target (used with target)",
                     [](Scene& s) -> double& { return s.ball.launch.flight_time_s; }));
}

// The person: where, which hand, colours.
void CharacterKeys(std::vector<KeyEntry>* k) {
  // Character.
  k->push_back(Vec3("character.position", Closed(-100.0, 100.0), "feet, on the ground (z is ignored: 0)",
                   [](Scene& s) -> Eigen::Vector3d& { return s.character.position; }));
  k->push_back(Number("character.yaw_deg", Closed(-360.0, 360.0), "facing; 0 = +x",
                     [](Scene& s) -> double& { return s.character.yaw_deg; }));
  k->push_back(Choice<Side>("character.hand", "the catching hand",
                           [](Scene& s) -> Side& { return s.character.hand; }));
  k->push_back(OptionalVec3("character.initial_fixation", Closed(-100.0, 100.0),
                           "where the eye looks before the throw; null = the launch position",
                           [](Scene& s) -> std::optional<Eigen::Vector3d>& { return s.character.initial_fixation; }));
  k->push_back(Vec3("character.shirt_color", Closed(0.0, 1.0), "linear RGB of torso and upper arms",
                   [](Scene& s) -> Eigen::Vector3d& { return s.character.shirt_color; }));
  k->push_back(Vec3("character.skin_color", Closed(0.0, 1.0), "linear RGB of head, forearms and hands",
                   [](Scene& s) -> Eigen::Vector3d& { return s.character.skin_color; }));
}

// The eye: camera, sampling, sensor, optics, binocular.
void EyeKeys(std::vector<KeyEntry>* k) {
  // Eye.
  k->push_back(Choice<CameraKind>("eye.camera", "eye camera model (fisheye: equidistant)",
                                 [](Scene& s) -> CameraKind& { return s.eye.camera; }));
  {
    KeyEntry e = Size2("eye.image_size", 8, 4096, "eye image size in pixels (with mar0_arcmin: derived)",
                       [](Scene& s) { return IntPairRef{s.eye.width, s.eye.height}; });
    k->push_back(std::move(e));
  }
  k->push_back(Integer("eye.samples_per_pixel", 1, 1024, "anti-aliasing samples per pixel",
                      [](Scene& s) -> int& { return s.eye.samples_per_pixel; }));
  k->push_back(Bool("eye.adaptive_sampling",
                   "one sample per pixel, all samples_per_pixel only in 4 x 4 packets near an edge of the "
                   "one-sample image (object, depth jump, colour step, moving part); refined pixels are "
                   "exactly full sampling's",
                   [](Scene& s) -> bool& { return s.eye.adaptive_sampling; }));
  k->push_back(Number("eye.adaptive_threshold", Closed(0.0, 255.0),
                     "adaptive sampling: sRGB levels (of 255) between neighbouring one-sample pixels that "
                     "count as an edge; 0 = any difference",
                     [](Scene& s) -> double& { return s.eye.adaptive_threshold; }));
  k->push_back(Integer("eye.smear_samples_per_pixel", 0, 1024,
                      "samples per pixel (and time strata) in 4 x 4 packets near the ball when it moves "
                      "during the exposure (its smear): a few time samples print a smear as speckle; "
                      "0 (or up to samples_per_pixel): no extra samples",
                      [](Scene& s) -> int& { return s.eye.smear_samples_per_pixel; }));
  k->push_back(Number("eye.fov_deg", {1.0, 170.0, false, false}, "horizontal field of view",
                     [](Scene& s) -> double& { return s.eye.fov_deg; }));
  k->push_back(Number("eye.e2_deg", Closed(0.1, 30.0), "foveated: eccentricity where pixel size doubles",
                     [](Scene& s) -> double& { return s.eye.e2_deg; }));
  k->push_back(Number("eye.mar0_arcmin", Closed(0.0, 60.0),
                     "foveated: central pixel size; 0 = derived from image_size and fov_deg",
                     [](Scene& s) -> double& { return s.eye.mar0_arcmin; }));
  k->push_back(Number("eye.exposure_s", Closed(0.0, 0.1), "shutter time ending at the frame; 0 = no blur",
                     [](Scene& s) -> double& { return s.eye.exposure_s; }));
  k->push_back(Integer("eye.exposure_steps", 2, 129, "poses sampled over the exposure (motion piecewise between)",
                      [](Scene& s) -> int& { return s.eye.exposure_steps; }));
  k->push_back(Number("eye.light_level", Closed(0.0, 1e7),
                     "sensor: photo-electrons a white pixel collects per frame; 0 = no sensor noise",
                     [](Scene& s) -> double& { return s.eye.light_level; }));
  k->push_back(Number("eye.read_noise_e", Closed(0.0, 1000.0), "sensor: read noise, electrons RMS (with light_level)",
                     [](Scene& s) -> double& { return s.eye.read_noise_e; }));
  k->push_back(Bool("eye.binocular",
                   "two eyes: the other one, interocular_m from the dominant one, verges on its line of sight "
                   "and adds depth from disparity; its frames go to eye_left/ or eye_right/",
                   [](Scene& s) -> bool& { return s.eye.binocular; }));
  k->push_back(Number("eye.interocular_m", Closed(0.0, 0.2),
                     "binocular: distance between the eyes' centres (adults: mean 63 mm, Dodgson 2004); 0 = one eye's view twice",
                     [](Scene& s) -> double& { return s.eye.interocular_m; }));
  k->push_back(Choice<Side>("eye.dominant", "binocular: the eye whose frame the timeline and eye/ hold",
                           [](Scene& s) -> Side& { return s.eye.dominant; }));
  k->push_back(Number("eye.vergence_time_constant_s", Closed(0.0, 5.0),
                     "binocular: first-order lag of vergence on the estimated depth (vergence as low-pass "
                     "filters, Pobuda & Erkelens 1993); 0 = immediate",
                     [](Scene& s) -> double& { return s.eye.vergence_time_constant_s; }));
  k->push_back(Bool("eye.other_eye_whole_frame",
                   "binocular: render the other eye's whole frame; false = only the tiles around the window "
                   "its gate searches (the whole frame before there is an estimate), which measures the same "
                   "ball at a fraction of the cost",
                   [](Scene& s) -> bool& { return s.eye.other_eye_whole_frame; }));
  k->push_back(Number("eye.vergence_near_m", Closed(0.01, 10.0),
                     "binocular: the nearest point the eyes converge on (near point of convergence: under 10 cm)",
                     [](Scene& s) -> double& { return s.eye.vergence_near_m; }));
}

// Perception: the detector, its noise and delays.
void PerceptionKeys(std::vector<KeyEntry>* k) {
  // Perception.
  k->push_back(Number("perception.acuity_arcmin", Closed(0.1, 60.0), "foveal minimum angle of resolution: the direction noise of both models (20/20 = 1 arcmin)",
                     [](Scene& s) -> double& { return s.perception.acuity_arcmin; }));
  k->push_back(Intervals("perception.occlusions", "the ball is not visible in these windows",
                        [](Scene& s) -> std::vector<Interval>& { return s.perception.occlusions; }));
  k->push_back(Integer("perception.min_blob_px", 1, 10000, "less seen ball coverage (pixels) than this: too_small",
                      [](Scene& s) -> int& { return s.perception.min_blob_px; }));
  k->push_back(Choice<NoiseModel>("perception.noise_model",
                     "neural: a person, the report's eye-frame noise (Eq. 1) on top of the image's; image: "
                     "what the image shows, blurred by the acuity only",
                     [](Scene& s) -> NoiseModel& { return s.perception.noise_model; }));
  k->push_back(Number("perception.coverage_noise", Positive(1.0), "image: prior noise of a pixel's ball coverage",
                     [](Scene& s) -> double& { return s.perception.coverage_noise; }));
  k->push_back(Number("perception.depth_weber", Closed(0.0, 1.0), "image: floor of the relative depth error",
                     [](Scene& s) -> double& { return s.perception.depth_weber; }));
  k->push_back(Number("perception.chroma_tolerance", Positive(0.5), "chromaticity distance still the ball's colour",
                     [](Scene& s) -> double& { return s.perception.chroma_tolerance; }));
  k->push_back(Number("perception.gate_sigmas", Closed(1.0, 100.0), "Mahalanobis radius of the gate",
                     [](Scene& s) -> double& { return s.perception.gate_sigmas; }));
  k->push_back(Number("perception.binned_radius_px", Closed(0.0, 1000.0),
                     "a gated ball predicted at least twice this radius (pixels) is measured on the image "
                     "binned to about it, the full image deciding where that fails; 0 = never binned",
                     [](Scene& s) -> double& { return s.perception.binned_radius_px; }));
  k->push_back(Number("perception.neural_e2_deg", Closed(0.1, 90.0), "neural: eccentricity where the spread doubles (E2 0.75-3 deg: Strasburger et al. 2011)",
                     [](Scene& s) -> double& { return s.perception.neural_e2_deg; }));
  k->push_back(Number("perception.neural_depth_weber", Closed(0.0, 1.0), "neural: depth noise / range (cf. speed 0.06-0.07, McKee 1981; time to contact 0.04-0.09, Regan & Gray 2000)",
                     [](Scene& s) -> double& { return s.perception.neural_depth_weber; }));
  k->push_back(Number("perception.stereo_acuity_arcsec", Closed(0.0, 3600.0),
                     "neural, binocular: the disparity noise a person adds (stereo acuity: tens of arcseconds, "
                     "about 20-40 in good observers: Howard & Rogers 2002, Seeing in Depth)",
                     [](Scene& s) -> double& { return s.perception.stereo_acuity_arcsec; }));
  k->push_back(Bool("perception.retinal_motion",
                   "with an exposure, the ball's streak over it (its retinal motion) measured as well and given "
                   "to the ukf and ekf as the velocity half of the report's Eq. 1; the swept-cap fit then runs "
                   "on every streaked frame (about 13 times a bare inRange); off, as the loop does not gain from it yet "
                   "(README, Perception)",
                   [](Scene& s) -> bool& { return s.perception.retinal_motion; }));
  k->push_back(Bool("perception.faint_streaks",
                   "with an exposure, a streak the colour test cannot find (a ball swept over more than about "
                   "two diameters) found by unmixing each pixel against its background and measured by the "
                   "swept cap; off, as it measures a few percent of them confidently wrong (README, Perception)",
                   [](Scene& s) -> bool& { return s.perception.faint_streaks; }));
  k->push_back(Bool("perception.looming",
                   "the ball's growth on the retina since a measured frame 50-200 ms before, as the rate of "
                   "its range's logarithm (its true size cancels), given to the ukf and ekf with the range",
                   [](Scene& s) -> bool& { return s.perception.looming; }));
  k->push_back(Number("perception.neural_ttc_weber", Closed(0.0, 1.0),
                     "neural, looming: the noise of the rate of expansion / the rate (time to contact is "
                     "discriminated to 4-9%: Regan & Gray 2000)",
                     [](Scene& s) -> double& { return s.perception.neural_ttc_weber; }));
  k->push_back(Number("perception.latency_s", Closed(0.0, 1.0),
                     "visual delay: a measurement of time t reaches the estimator at t + latency_s (people: "
                     "about 100 ms from image to on-line correction, Brenner & Smeets 1997)",
                     [](Scene& s) -> double& { return s.perception.latency_s; }));
  k->push_back(Number("perception.suppression_before_s", Closed(0.0, 0.5),
                     "saccadic suppression: no measurement from frames taken during a saccade, nor this long before its onset ... "
                     "(Burr, Morrone & Ross 1994: from ~50 ms before)",
                     [](Scene& s) -> double& { return s.perception.suppression_before_s; }));
  k->push_back(Number("perception.suppression_after_s", Closed(0.0, 0.5),
                     "... to this long after its end (Burr, Morrone & Ross 1994: to ~50 ms after)",
                     [](Scene& s) -> double& { return s.perception.suppression_after_s; }));
}

// The estimator.
void EstimatorKeys(std::vector<KeyEntry>* k) {
  // Estimator.
  k->push_back(Choice<FilterKind>("estimator.filter",
                     "ukf; ekf (autodiff Jacobians); kf (Cartesian conversion, gravity only: Yeo et al.)",
                     [](Scene& s) -> FilterKind& { return s.estimator.filter; }));
  k->push_back(Number("estimator.accel_noise_psd", NonNegative(100.0), "white acceleration density (m^2/s^3)",
                     [](Scene& s) -> double& { return s.estimator.accel_noise_psd; }));
  k->push_back(Number("estimator.initial_velocity_sigma_mps", Positive(100.0), "velocity prior",
                     [](Scene& s) -> double& { return s.estimator.initial_velocity_sigma_mps; }));
  k->push_back(Number("estimator.ukf_alpha", Positive(1.0), "UKF sigma-point spread",
                     [](Scene& s) -> double& { return s.estimator.ukf_alpha; }));
  k->push_back(Number("estimator.ukf_beta", Closed(0.0, 10.0), "UKF prior knowledge (2: Gaussian)",
                     [](Scene& s) -> double& { return s.estimator.ukf_beta; }));
  k->push_back(Number("estimator.ukf_kappa", Closed(-5.0, 100.0), "UKF secondary scaling",
                     [](Scene& s) -> double& { return s.estimator.ukf_kappa; }));
  k->push_back(Integer("estimator.update_iterations", 1, 20,
                      "updates per measurement (ukf, ekf): 1 = standard, more = iterated linearisation",
                      [](Scene& s) -> int& { return s.estimator.update_iterations; }));
  k->push_back(Number("estimator.gate_probability", Positive(1.0),
                     "chi-square gate on the NIS (3 dof): 0.999 = NIS 16.27; 1 = no gate",
                     [](Scene& s) -> double& { return s.estimator.gate_probability; }));
  k->push_back(Integer("estimator.reacquire_after", 1, 1000, "gate rejections in a row that restart the track",
                      [](Scene& s) -> int& { return s.estimator.reacquire_after; }));
  k->push_back(Number("estimator.history_s", Closed(0.0, 5.0), "how late an out-of-order measurement is still applied",
                     [](Scene& s) -> double& { return s.estimator.history_s; }));
  k->push_back(Integer("estimator.size_hypotheses", 1, 64,
                      "with vary.ball_radius_m, the ball's radius known only to its range: one tracker per slice "
                      "of it, weighted by how well each foresees the measurements (the size whose flight falls "
                      "with g wins); 1 = the nominal radius only, its spread added to each range as if new",
                      [](Scene& s) -> int& { return s.estimator.size_hypotheses; }));
}

// Gaze, head, hand and body control.
void MotorKeys(std::vector<KeyEntry>* k) {
  k->push_back(Bool("motor.saccades", "false: no saccades", [](Scene& s) -> bool& { return s.motor.saccades; }));
  k->push_back(Bool("motor.pursuit", "false: no smooth pursuit", [](Scene& s) -> bool& { return s.motor.pursuit; }));
  k->push_back(Bool("motor.head", "false: head fixed on the torso", [](Scene& s) -> bool& { return s.motor.head; }));
  k->push_back(Number("motor.saccade_sigma_threshold_m", Positive(10.0), "first saccade waits for est_sigma_m below (the initial saccade waits for a significant position: the report)",
                     [](Scene& s) -> double& { return s.motor.saccade_sigma_threshold_m; }));
  k->push_back(Number("motor.saccade_max_wait_s", Closed(0.0, 10.0),
                     "... or fires this long after the first estimate (saccade latency 100-300 ms: Carpenter, "
                     "Movements of the Eyes)",
                     [](Scene& s) -> double& { return s.motor.saccade_max_wait_s; }));
  k->push_back(Number("motor.visuomotor_cycle_s", Closed(0.05, 1.0), "period of saccade, head and hand plans (~200 ms between saccades: Carpenter)",
                     [](Scene& s) -> double& { return s.motor.visuomotor_cycle_s; }));
  k->push_back(Number("motor.saccade_min_amplitude_deg", Closed(0.0, 30.0), "smaller gaze errors: no saccade",
                     [](Scene& s) -> double& { return s.motor.saccade_min_amplitude_deg; }));
  k->push_back(Number("motor.saccade_max_amplitude_deg", Closed(1.0, 180.0), "larger gaze errors: no saccade",
                     [](Scene& s) -> double& { return s.motor.saccade_max_amplitude_deg; }));
  k->push_back(Number("motor.saccade_ms_per_deg", Closed(0.5, 10.0), "main sequence slope (2.2-2.7 ms/deg: Bahill, Clark & Stark 1975)",
                     [](Scene& s) -> double& { return s.motor.saccade_ms_per_deg; }));
  k->push_back(Number("motor.saccade_intercept_ms", Closed(5.0, 100.0), "main sequence intercept (20-30 ms: Bahill, Clark & Stark 1975)",
                     [](Scene& s) -> double& { return s.motor.saccade_intercept_ms; }));
  k->push_back(Number("motor.pursuit_gain", Closed(0.0, 1.5), "pursuit velocity / predicted target velocity (0.8-0.95: Lisberger 1987; de Brouwer et al. 2002)",
                     [](Scene& s) -> double& { return s.motor.pursuit_gain; }));
  k->push_back(Number("motor.pursuit_position_gain", Closed(0.0, 1.0),
                     "share of the gaze error pursuit removes per update (report: 1)",
                     [](Scene& s) -> double& { return s.motor.pursuit_position_gain; }));
  k->push_back(Number("motor.pursuit_max_speed_deg_s", Closed(1.0, 1000.0), "pursuit speed limit",
                     [](Scene& s) -> double& { return s.motor.pursuit_max_speed_deg_s; }));
  k->push_back(Number("motor.oculomotor_range_deg", Closed(5.0, 90.0), "eye-in-head limit (saturates near 35-45 deg: Freedman & Sparks 1997)",
                     [](Scene& s) -> double& { return s.motor.oculomotor_range_deg; }));
  k->push_back(Number("motor.head_dead_zone_deg", Closed(0.0, 90.0), "Eq. (4): the head takes the gaze shift beyond (little head movement below ~20 deg: Freedman & Sparks 1997)",
                     [](Scene& s) -> double& { return s.motor.head_dead_zone_deg; }));
  k->push_back(Number("motor.head_duration_s", Closed(0.05, 2.0), "head submovement duration",
                     [](Scene& s) -> double& { return s.motor.head_duration_s; }));
  k->push_back(Number("motor.hand_duration_s", Closed(0.05, 2.0), "reactive hand submovement duration",
                     [](Scene& s) -> double& { return s.motor.hand_duration_s; }));
  k->push_back(Number("motor.ready_depression_deg", Closed(0.0, 80.0), "ready pose below the gaze (Eq. 6)",
                     [](Scene& s) -> double& { return s.motor.ready_depression_deg; }));
  k->push_back(Number("motor.ready_distance_m", Closed(0.1, 1.0), "ready pose distance from the eye",
                     [](Scene& s) -> double& { return s.motor.ready_distance_m; }));
  k->push_back(Number("motor.ready_palm_elevation_deg", Closed(-90.0, 90.0),
                     "the ready palm faces the way the eye looks, tilted up this much",
                     [](Scene& s) -> double& { return s.motor.ready_palm_elevation_deg; }));
  k->push_back(Number("motor.catch_distance_m", Closed(0.2, 1.2), "preferred interception distance from the shoulder (reach 0.72 m)",
                     [](Scene& s) -> double& { return s.motor.catch_distance_m; }));
  k->push_back(Number("motor.decision_sigma_m", Positive(5.0), "decide once the interception point is this certain (or at the latest start)",
                     [](Scene& s) -> double& { return s.motor.decision_sigma_m; }));
  k->push_back(Number("motor.falling_sigmas", Closed(0.0, 10.0),
                     "... or once the ball is seen falling, v_z this many sigmas below 0 (the final movement "
                     "starts just after the apex: Amazeen et al. 2001, 89 ms in self-tosses)",
                     [](Scene& s) -> double& { return s.motor.falling_sigmas; }));
  k->push_back(Number("motor.min_final_duration_s", Closed(0.02, 1.0), "shortest final hand submovement",
                     [](Scene& s) -> double& { return s.motor.min_final_duration_s; }));
  k->push_back(Number("motor.capture_radius_m", Closed(0.005, 0.5), "ball centre this close to the palm: in the hand",
                     [](Scene& s) -> double& { return s.motor.capture_radius_m; }));
  k->push_back(Number("motor.touch_radius_m", Closed(0.005, 0.5), "ball centre this close to the palm: touches the hand",
                     [](Scene& s) -> double& { return s.motor.touch_radius_m; }));
  k->push_back(Number("motor.grasp_duration_s", Closed(0.02, 1.0), "the grasp closes over this, ending with the last submovement",
                     [](Scene& s) -> double& { return s.motor.grasp_duration_s; }));
  k->push_back(Number("motor.grasp_tolerance_s", Closed(0.0, 1.0), "a ball arriving this long after the grasp shut is still held",
                     [](Scene& s) -> double& { return s.motor.grasp_tolerance_s; }));
  k->push_back(Number("motor.palm_attack_tolerance_deg", Closed(1.0, 180.0),
                     "palm normal within this of the incoming ball's direction: the palm faces it",
                     [](Scene& s) -> double& { return s.motor.palm_attack_tolerance_deg; }));
  k->push_back(Number("motor.ik_damping", Closed(1e-6, 1.0), "damped least squares lambda",
                     [](Scene& s) -> double& { return s.motor.ik_damping; }));
  k->push_back(Number("motor.ik_blend", Closed(0.0, 1.0), "share of the new IK solution against the previous posture",
                     [](Scene& s) -> double& { return s.motor.ik_blend; }));
}

// The simulation's steps, the light, the third-person view and the world.
void WorldKeys(std::vector<KeyEntry>* k) {
  // Sim.
  k->push_back(Number("sim.dt_before_pursuit_s", Closed(0.001, 0.1), "tick before pursuit begins and while a saccade runs",
                     [](Scene& s) -> double& { return s.sim.dt_before_pursuit_s; }));
  k->push_back(Number("sim.dt_pursuit_s", Closed(0.001, 0.1), "tick once pursuit runs",
                     [](Scene& s) -> double& { return s.sim.dt_pursuit_s; }));
  k->push_back(Number("sim.after_catch_s", Closed(0.0, 5.0), "simulated time after the catch",
                     [](Scene& s) -> double& { return s.sim.after_catch_s; }));
  // Light.
  k->push_back(Vec3("light.sun_direction", Closed(-1.0, 1.0), "towards the sun (normalised)",
                   [](Scene& s) -> Eigen::Vector3d& { return s.light.sun_direction; }));
  k->push_back(Number("light.sun_intensity", Closed(0.0, 100.0), "sun irradiance (linear units)",
                     [](Scene& s) -> double& { return s.light.sun_intensity; }));
  k->push_back(Number("light.ambient", Closed(0.0, 100.0), "ambient light (linear units)",
                     [](Scene& s) -> double& { return s.light.ambient; }));
  // Third-person view.
  k->push_back(Vec3("third_person.position", Closed(-100.0, 100.0), "video camera position",
                   [](Scene& s) -> Eigen::Vector3d& { return s.third_person.position; }));
  k->push_back(Vec3("third_person.look_at", Closed(-100.0, 100.0), "video camera target",
                   [](Scene& s) -> Eigen::Vector3d& { return s.third_person.look_at; }));
  k->push_back(Number("third_person.fov_deg", Closed(5.0, 150.0), "video horizontal field of view",
                     [](Scene& s) -> double& { return s.third_person.fov_deg; }));
  k->push_back(Size2("third_person.image_size", 16, 4096, "video frame size",
                    [](Scene& s) { return IntPairRef{s.third_person.width, s.third_person.height}; }));
  k->push_back(Integer("third_person.samples_per_pixel", 1, 1024, "video anti-aliasing",
                      [](Scene& s) -> int& { return s.third_person.samples_per_pixel; }));
  // World.
  k->push_back(Distractors("world.distractors", "static spheres: [{position: [x, y, z], radius_m: r, color: [r, g, b]}]",
                          [](Scene& s) -> std::vector<Distractor>& { return s.world.distractors; }));
  k->push_back(Vec3("world.ground_color", Closed(0.0, kMaxWorldColor),
                   "linear RGB multiplier of the ground's albedo (tiles and grain); [1, 1, 1] = as textured",
                   [](Scene& s) -> Eigen::Vector3d& { return s.world.ground_color; }));
  k->push_back(Vec3("world.wall_color", Closed(0.0, kMaxWorldColor),
                   "linear RGB multiplier of the walls' albedo (bricks and mortar); [1, 1, 1] = as textured",
                   [](Scene& s) -> Eigen::Vector3d& { return s.world.wall_color; }));
  k->push_back(Number("world.texture_scale", Closed(kMinTextureScale, kMaxTextureScale),
                     "size multiplier of the ground tiles, grain and bricks: 2 = twice as large",
                     [](Scene& s) -> double& { return s.world.texture_scale; }));
}

// Variation between trials.
void VaryKeys(std::vector<KeyEntry>* k) {
  // Variation between trials.
  k->push_back(Vec3("vary.launch_offset_m", Closed(0.0, 10.0), "half-widths of the launch point's variation",
                   [](Scene& s) -> Eigen::Vector3d& { return s.vary.launch_offset_m; }));
  k->push_back(Vec3("vary.target_offset_m", Closed(0.0, 2.0), "half-widths of the target's variation",
                   [](Scene& s) -> Eigen::Vector3d& { return s.vary.target_offset_m; }));
  k->push_back(RangeKey("vary.flight_time_s", Closed(0.1, 10.0), "[min, max] of the flight time, or []",
                       [](Scene& s) -> std::vector<double>& { return s.vary.flight_time_s; }));
  k->push_back(RangeKey("vary.ball_radius_m", Closed(0.005, 0.5), "[min, max] of the ball radius, or []",
                       [](Scene& s) -> std::vector<double>& { return s.vary.ball_radius_m; }));
  k->push_back(Number("vary.ball_color_jitter", Closed(0.0, 1.0), "+- on each linear colour channel",
                     [](Scene& s) -> double& { return s.vary.ball_color_jitter; }));
  k->push_back(RangeKey("vary.sun_intensity", Closed(0.0, 100.0), "[min, max] of the sun, or []",
                       [](Scene& s) -> std::vector<double>& { return s.vary.sun_intensity; }));
  k->push_back(RangeKey("vary.ambient", Closed(0.0, 100.0), "[min, max] of the ambient light, or []",
                       [](Scene& s) -> std::vector<double>& { return s.vary.ambient; }));
  k->push_back(Number("vary.sun_azimuth_deg", Closed(0.0, 180.0), "+- rotation of the sun about the vertical",
                     [](Scene& s) -> double& { return s.vary.sun_azimuth_deg; }));
  k->push_back(Number("vary.ground_color_jitter", Closed(0.0, 1.0),
                     "+- on each channel of world.ground_color (clamped to its range)",
                     [](Scene& s) -> double& { return s.vary.ground_color_jitter; }));
  k->push_back(Number("vary.wall_color_jitter", Closed(0.0, 1.0),
                     "+- on each channel of world.wall_color (clamped to its range)",
                     [](Scene& s) -> double& { return s.vary.wall_color_jitter; }));
  k->push_back(RangeKey("vary.texture_scale", Closed(kMinTextureScale, kMaxTextureScale),
                       "[min, max] of world.texture_scale, or []",
                       [](Scene& s) -> std::vector<double>& { return s.vary.texture_scale; }));
}

// What a trial writes.
void OutputKeys(std::vector<KeyEntry>* k) {
  // Output.
  k->push_back(Bool("output.eye_frames", "write DIR/eye/*.png", [](Scene& s) -> bool& { return s.output.eye_frames; }));
  k->push_back(Bool("output.video", "write DIR/view.mp4", [](Scene& s) -> bool& { return s.output.video; }));
  k->push_back(Bool("output.plots", "write plots with matplotlib", [](Scene& s) -> bool& { return s.output.plots; }));
}

std::vector<KeyEntry> BuildKeys() {
  std::vector<KeyEntry> k;
  BallKeys(&k);
  CharacterKeys(&k);
  EyeKeys(&k);
  PerceptionKeys(&k);
  EstimatorKeys(&k);
  MotorKeys(&k);
  WorldKeys(&k);
  VaryKeys(&k);
  OutputKeys(&k);
  return k;
}

}  // namespace

const std::vector<KeyEntry>& SceneKeys() {
  static const std::vector<KeyEntry> keys = BuildKeys();
  return keys;
}

}  // namespace eyecatch::scenes::internal
