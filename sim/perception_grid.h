#pragma once
// The perception test set: how well the detector measures the ball over the conditions people will
// hit, cell by cell. A cell is a light level (no sensor noise, or photo-electrons at white with read
// noise) x an exposure (still, or 5-20 ms with the eye pursuing or in a saccade) x an eye camera
// (foveated, pinhole, fisheye) x a ball colour; within it each frame draws the gaze (walls, ground,
// sky behind), the ball's distance (log-uniform), eccentricity and, with an exposure, its velocity
// and the eye's rotation. Only frames whose ball is wholly visible (on min_visible_px pixel centres or
// more) and inside the image at both ends of the exposure count (the id AOV; truth labels only).
// Each frame is rendered through the renderer's public API and measured by the detector the scene
// configures (sim/stage_options.h) as the image-limited observer without its acuity (what the image
// shows), ungated; the measurement is scored against the ball at
// mid-exposure in the measurement's own eye frame. Deterministic: every draw comes from
// RandomStream(seed, kTest, {cell, attempt}).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perception/ball_detector.h"
#include "scenes/scene.h"

namespace eyecatch::sim {

enum class EyeMotion { kStill, kPursuit, kSaccade };
const char* EyeMotionName(EyeMotion motion);  // "still" | "pursuit" | "saccade"

struct ExposureCase {
  double exposure_s = 0.0;
  EyeMotion motion = EyeMotion::kStill;
};

struct PerceptionGridOptions {
  std::vector<double> light_levels{0.0, 100.0, 40.0, 20.0};  // 0: no sensor noise
  double read_noise_e = 3.0;
  std::vector<ExposureCase> exposures{{0.0, EyeMotion::kStill},    {0.005, EyeMotion::kPursuit},
                                      {0.01, EyeMotion::kPursuit}, {0.02, EyeMotion::kPursuit},
                                      {0.01, EyeMotion::kSaccade}, {0.02, EyeMotion::kSaccade}};
  std::vector<CameraKind> cameras{CameraKind::kFoveated, CameraKind::kPinhole, CameraKind::kFisheye};
  // The ball's colours, taken in turn: the scene's orange and a yellow-green tennis ball.
  std::vector<Eigen::Vector3d> colors{{1.0, 0.45, 0.05}, {0.55, 0.75, 0.08}};
  int frames_per_cell = 16;
  int min_visible_px = 3;
  // A frame whose ball's visible SNR (sim/visible_snr.h) is at least this counts as clearly visible:
  // GridCell::visible, visible_measured.
  double visible_snr = 30.0;
  int image_size = 128;
  double min_depth_m = 0.5, max_depth_m = 8.0;
  double max_ecc_deg = 40.0;                   // and 0.9 of the camera's half field of view
  double pursuit_deg_s[2] = {10.0, 60.0};      // the eye's speed while the shutter is open
  double saccade_deg_s[2] = {150.0, 400.0};
  double ball_speed_mps[2] = {1.0, 10.0};
  std::uint64_t seed = 1;
  std::function<void(int done, int total)> progress;
};

// One frame of a cell, as measured: what was drawn, the detector's verdict and, with a measurement,
// its errors in its own sigmas (for finding where the covariance is wrong).
struct GridFrame {
  double distance_m = 0.0, ecc_deg = 0.0;
  perception::Reason reason = perception::Reason::kNone;  // the detector's (kNone: measured, not inflated)
  bool measured = false;
  double radius_px = 0.0;      // the ball's seen radius (pixels)
  double snr = 0.0;            // pooled: the matched filter's (0: a clean image)
  double visible_snr = 0.0;    // the ideal observer's (sim/visible_snr.h), whatever the detector
  double direction_md = 0.0;   // Mahalanobis distance in direction (2 dof; 3 sigma at 3)
  double range_z = 0.0;        // range error / its sigma
  double direction_arcmin = 0.0, range_percent = 0.0;
  double direction_sigma_arcmin = 0.0, range_sigma_percent = 0.0;  // the measurement's (direction: RMS of its axes)
  double rho_arcmin = 0.0;     // the ball's measured angular radius
  // With an exposure and the ball's coverage measured: its streak (perception::Streak) against the true
  // one (the ball's [az, el] at close from the eye at close less at open from the eye at open), the
  // sign taken nearer the truth (a streak has none): Mahalanobis distance (2 dof), the error along the
  // true streak in its sigmas (signed: + too long), the true length and the moments' (arcmin, resolved or not).
  bool streak = false, streak_resolved = false;
  double streak_md = 0.0, streak_along_z = 0.0;
  double streak_true_arcmin = 0.0, streak_arcmin = 0.0;
};

struct GridCell {
  double light_level = 0.0;
  ExposureCase exposure;
  CameraKind camera = CameraKind::kFoveated;
  Eigen::Vector3d color = Eigen::Vector3d::Zero();
  int frames = 0;              // ball wholly visible and inside the image
  int measured = 0;
  int visible = 0, visible_measured = 0;  // frames clearly visible (PerceptionGridOptions::visible_snr), and of them measured
  int direction_inside = 0;    // of the measured: inside 3 sigma in direction (Mahalanobis, 2 dof)
  int range_inside = 0;        // ... and in range
  int streaks = 0, streak_inside = 0;  // frames with a streak measured, and inside 3 sigma (2 dof)
  double median_direction_arcmin = 0.0, median_range_percent = 0.0;  // of the measured
  double median_direction_px = 0.0;  // in local pixels (the camera's angular pixel size there)
  std::int64_t primary_rays = 0, full_primary_rays = 0;  // rendered, of the counted frames (render::Frame)
  std::map<std::string, int> reasons;  // why not measured (or why inflated), by name
  std::vector<double> direction_errors_arcmin, range_errors_percent;  // of the measured, frame by frame
  std::vector<GridFrame> frame_results;  // every counted frame, in order
};

std::vector<GridCell> RunPerceptionGrid(const scenes::Scene& base, const PerceptionGridOptions& options);

// One row a cell: the CSV with a header, and a Markdown table. GridSummary: the cells of one light
// level and exposure pooled over the cameras and balls, a row each (the README's table).
std::string GridCsv(const std::vector<GridCell>& cells);
std::string GridMarkdown(const std::vector<GridCell>& cells);
// Every counted frame, a row each, with its cell's light, exposure, camera and ball.
std::string GridFramesCsv(const std::vector<GridCell>& cells);
std::string GridSummary(const std::vector<GridCell>& cells);

}  // namespace eyecatch::sim
