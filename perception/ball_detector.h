#pragma once
// Perception: from one eye image, the camera model that made it and the eye pose of that frame, to an
// eye-frame measurement of the ball with its covariance, or a reason why there is none. It never sees
// the world: only pixels, the camera model, the eye pose, and what the observer knows in advance (the
// ball's colour and size, the estimator's prediction for the gate). Works on any CameraModel: the
// foveated retina and pinhole images alike, since every step below is done on rays.
//
// Steps:
//  1. Segment: ball-coloured pixels by linear chromaticity (internal/chroma_classifier.h), robust to
//     shading and shadow, in the gate's window (the whole image without a gate, or when the window
//     holds nothing ball-coloured, so that the reason can tell no_blob from outside_gate).
//  2. Components (8-connected); choose the one whose centroid is nearest the gate's prediction in
//     Mahalanobis distance, within gate_sigmas (else outside_gate: a distractor is refused here);
//     without a gate, the one nearest the visual axis (where the eye fixates: the thrower's hand).
//  3. Coverage: each pixel of the blob's edge band unmixed into the ball's colour direction (any
//     brightness) and the background just outside it, p = a c_ball + beta g: alpha = 1 - beta
//     (interior: 1, beyond the band: 0; internal/edge_coverage.h). With an exposure, the band grows
//     over a streak's fading tail (the ball's own motion), and the streak's length then inflates the
//     covariance (step 5) as the eye's sweep does.
//  4. Cone: the cap fitted to the coverages on rays (perception/cap_fit.h), started from the moments
//     (solid-angle-weighted mean ray; angular radius from the solid angle Omega = 2 pi (1 - cos rho)):
//     direction = its axis, range = R / sin(rho).
//  5. Covariance from what the image could tell: the fit's (J^T J)^-1, which holds the local pixel
//     size at that eccentricity, the warp's anisotropy (both through the pixel footprints) and the
//     blob's size (through the number of edge pixels), times the coverage noise the residuals show,
//     its part beyond the render noise counted over edge_correlation_px pixels (errors from a texture
//     run along the edge), plus floors in local pixels; range by the Jacobian of R / sin(rho):
//     sigma_range = range^2 cos(rho) / R sigma_rho (the square of distance), floored by a Weber
//     fraction. In z = [az, el, range] (core/eye_coordinates.h). The constants were fitted on rendered
//     sets of other seeds than the tests' (98.9% of direction errors, 99.2-99.4% of depth errors
//     inside 3 sigma on held-out sets, rms of error / sigma 0.8 and 0.96).
//  6. Honest failures: no_blob, too_small (seen coverage under min_blob_px pixels), at_border (the cap
//     is cut by the image border: fitted to the visible arc), occluded (a part of the cap shows no
//     ball, told from the pixels alone: when the blob is not a whole disc, the largest circular arc of
//     its outline (internal/arc_search.h) decides the cap, fitted to the pixels along that arc), and
//     smeared (a streak: from the eye's sweep over the exposure when FrameInfo gives it, else from the
//     blob's elongation; direction from the streak's centroid, rho from its width). A cut, hidden or
//     smeared ball yields a measurement with the covariance inflated while enough of it is seen, and
//     none beyond; either way `reason` says which.
//  On a clean image, steps 3-6 are clean_measure.cc's, a function each (region and coverage, the box of
//     the band, moments, elongation, cap fit and seen fractions, the largest arc, covariance, verdict),
//     their thresholds the calibration options below.
//  With a noisy sensor (the observer knows its own: DetectorOptions::sensor), steps 1-6 pool the
//     evidence instead (internal/detector_impl.h, pooled_measure.cc): segmentation on the image
//     box-filtered at the scale the noise needs, and the cap fitted to all raw pixels' coverages, whose
//     noise the sensor model predicts; a ball the noise hides is low_snr.
//  With an exposure, on a clean image where the colour test finds no ball (a streak over more than
//     about two diameters, whose every pixel is too mixed with the background: faint_streaks),
//     faint_streak.cc unmixes each pixel against its local median, and measures the streak it finds by
//     the swept cap (smeared, no streak vector).
//  7. Retinal motion (with an exposure; retinal_motion.cc): the streak's vector, first from the
//     coverage's second moments about the axis (a disc swept by L along phi adds L^2 / 12 along phi:
//     their anisotropy (m00 - m11, 2 m01) = L^2 / 12 (cos 2 phi, sin 2 phi) tells L and phi, not the
//     sign), then with streak_fit from the swept cap fitted to the coverages (perception/swept_cap_fit.h;
//     on a clean image the blob's interior unmixed too, since a streak's ball covers it only part of
//     the exposure), its covariance the fit's plus streak_length_share of L and streak_radius_share
//     of rho every way. A streak whose anisotropy is within streak_sigmas of its noise is [0, 0] with
//     a covariance that holds every streak that short; one the fit cannot hold (it runs off the
//     region, or is longer than streak_max_diameters, its faint middle lost) is none. Its pixels are the
//     centre's, so where the verdict inflates the centre's sigmas (cut, hidden, smeared; pooled near
//     the threshold) the streak's grow by the same factor. With retinal_motion (the scene's
//     perception.retinal_motion) the measurement carries it over the exposure as a rate
//     (core/measurement.h); the perception grid scores it (GridFrame::streak_*: inside 3 sigma in
//     97-98% of measured frames over 5-20 ms exposures).
//  8. Noise model: "image" (the above) or "neural" (perception/neural_noise.h on top, seeded by frame).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/choices.h"
#include "core/image.h"
#include "core/measurement.h"
#include "perception/cap_fit.h"
#include "perception/gate.h"
#include "perception/neural_noise.h"
#include "perception/sensor_model.h"

namespace eyecatch::perception {

struct DetectorOptions {
  // What the observer knows in advance: the ball's nominal colour and size and, when trials draw them
  // (vary.*), the range they are drawn from: each linear channel within +- color_jitter of the
  // nominal, the radius uniform in [radius_min_m, radius_max_m] (both 0: exactly ball_radius_m). The
  // colour's range widens the chromaticity tolerance; the radius's enters the depth covariance.
  Eigen::Vector3d ball_color{1.0, 0.45, 0.05};  // linear RGB, nominal
  double ball_radius_m = 0.035;                 // nominal
  double color_jitter = 0.0;
  double radius_min_m = 0.0, radius_max_m = 0.0;
  // The observer's own sensor (its noise model). When one pixel's chromaticity noise exceeds
  // chroma_tolerance / pool_sigmas, the evidence is pooled (pooled_measure.cc): the image is
  // box-filtered over up to (2 max_pool_radius + 1)^2 pixels (capped by the gate's predicted ball
  // radius) to find the ball, and the cap fitted to every raw pixel's coverage; a ball whose
  // matched-filter signal-to-noise ratio is below min_snr is low_snr, not measured.
  SensorModel sensor;
  double pool_sigmas = 3.0;
  int max_pool_radius = 6;
  double min_snr = 8.0;
  // Ungated, when the pooled search measures nothing: the ball's evidence (its colour and the light it
  // hides) summed at scales of 1 to max_pool_radius pixels against the local background
  // (matched_search.cc), its pixels above this many sigmas (a chi-square of 2 dof above its square)
  // where the colour alone is matched_colour_z sigmas above zero, labelled and measured as a pooled blob
  // (0: not searched), kept when its SNR reaches matched_min_snr (the whole image at several scales:
  // far more places for chance than a gate's).
  double matched_z = 5.0;
  double matched_colour_z = 4.0;
  double matched_min_snr = 16.0;
  double pooled_floor_px = 0.2;     // pooled: floor of the direction's and rho's sigma, local pixels
  double pooled_floor_rel = 0.03;   // ... and as a share of rho
  // Pooled: the sigmas grow by sqrt(1 + (low_snr_inflation / SNR)^2): near the threshold the fit's
  // linearised covariance falls short of its errors (the cap's edge is then partly fitted to noise).
  // Fitted on the perception grid's seed 2 (not the tests' seeds): 97% inside 3 sigma at 20 e-.
  double low_snr_inflation = 12.0;
  int min_blob_px = 2;              // less seen coverage (pixels) than this: too_small
  int choice_min_px = 3;            // ungated, clean: the blob nearest the axis among those this large
  double chroma_tolerance = 0.07;   // chromaticity distance from the ball's that still counts as ball
  double min_brightness = 0.01;     // darker pixels (sum of linear RGB) are never ball
  double gate_sigmas = 4.0;         // Mahalanobis radius of the gate
  // On a clean image, a gated ball predicted at least 2 binned_radius_px in radius is measured on the
  // image binned s x s, s = floor(radius / binned_radius_px) up to max_binning (every step runs on
  // rays, so the binned camera model is all it needs): the work scales with the ball's size in binned
  // pixels, not its pixel count, and the floors in local pixels grow with the bins. Where that gives
  // no measurement, or one of a ball under half that scale, the full image decides. Without a gate
  // (detect, datasets) every ball is measured on pixels: bins cost a near ball's direction about 0.1
  // of a bin (1.8 arcmin against 0.7 on 4 x 4 foveal bins). 0: never binned.
  // The bins' measurement stands only when clean and round: a ball against another object (the hand
  // near the catch) mixes with it in the bins, looks elongated there (smear up to 0.6 for a ball a
  // third hidden) and its cut arc is too coarse to be found, so a binned detection that is occluded,
  // at the border or, without an exposure, smeared beyond binned_max_smear, goes to the full image.
  double binned_radius_px = 8.0;
  int max_binning = 4;
  double binned_max_smear = 0.3;
  static constexpr int kMaxBinning = 8;
  CapFitOptions fit;                // prior_sigma: a pixel's coverage noise before looking
  // The covariance's calibration (step 5): correlation length along the edge of the coverage noise
  // beyond prior_sigma, floors of the direction's and the angular radius's sigma in local pixels, and
  // a factor on the sigmas.
  double edge_correlation_px = 6.0;
  double direction_floor_px = 0.04;
  double radius_floor_px = 0.02;
  double covariance_scale = 1.0;
  double depth_weber = 0.002;       // floor of sigma_range / range
  double min_inside_fraction = 0.6; // a cap cut by the border to less than this: no measurement
  double min_visible_fraction = 0.5;  // a cap hidden beyond this: no measurement
  double occluded_below = 0.93;     // visible fraction under which the cap counts as occluded
  double arc_whole_fraction = 0.9;  // an outline this much on one circle is a whole disc
  double degraded_inflation = 2.0;  // factor on the sigmas of a cut or smeared ball (hidden: / sqrt(seen))
  double max_smear = 3.0;           // streak longer than this many ball diameters: no measurement
  double smear_above = 0.6;         // streak (in diameters) beyond which the blob counts as smeared
  // The clean measurement's calibration (clean_measure.cc; the pooled one shares the fit's tolerance,
  // the border's and the sweep's), each with what it decides:
  double fit_tolerance_px = 0.005;  // the cap fit stops on a step below this (local pixels)
  // A cap with less than this of it inside the image is cut by the border (at_border); only one with
  // more is checked for occlusion (and an arc's refit must keep more).
  double border_inside_fraction = 0.995;
  // The outline the arc search reads: edge-band pixels of coverage strictly between these.
  double outline_coverage_min = 0.15, outline_coverage_max = 0.85;
  double smear_pixelisation_px = 2.0;  // elongation up to this (local pixels) is the pixel grid's, no streak
  double occluded_sigmas = 3.0;        // a whole ball's seen fraction may fall this many sigmas short of 1
  // The arc search runs also on a blob elongated beyond this share of smear_above (a hidden disc looks
  // elongated too).
  double occlusion_smear_share = 0.5;
  // More inner rays than arc_subsample_above are thinned to about arc_subsample_to (a subsample keeps
  // circles from cutting the blob as well as all of them).
  int arc_subsample_above = 96, arc_subsample_to = 64;
  // The arc's cap may be at most arc_max_cap_factor / min_visible_fraction times the seen solid angle.
  double arc_max_cap_factor = 4.0;
  double arc_tolerance_px = 0.75;   // an outline ray this close to a circle (local pixels) lies on it
  double arc_band_px = 2.5;         // the refit's pixels: this many footprints' reach from the arc's circle
  // The arc's refit is taken when it sees at least this much less of its cap than the whole fit does.
  double arc_refit_margin = 0.03;
  // A sweep (the eye's, or a streak's length L) inflates the sigmas: rho by streak_rho_share L, the
  // direction by streak_across_share L every way, and a smeared ball's along the sweep by
  // streak_along_share L (streak_along_unstamped L without the efference copy, which leaves the
  // measurement at the frame's instant, half a streak from mid-exposure); a smeared ball's rho (its
  // width) by smeared_rho_share of it.
  double streak_rho_share = 0.3;
  double streak_across_share = 0.1;
  double streak_along_share = 0.25;
  double streak_along_unstamped = 0.5;
  double smeared_rho_share = 0.1;
  // A faint streak (faint_streak.cc; faint_streaks, off by default: README, Perception): with an
  // exposure, when the colour test finds no ball, a pixel counts as part ball where its unmixing
  // against the local background leaves a residual under faint_residual_share of its difference
  // from that background; the streak is where the 3 x 3 mean coverage reaches faint_seed_coverage;
  // it is measured by the swept cap up to faint_max_smear diameters long.
  bool faint_streaks = false;
  double faint_residual_share = 0.25;
  double faint_box_radii = 2.5;     // the background's median box: at least this many ball radii wide
  // ... and whose radiance a / alpha is at least this share of the background's or, before a bright
  // one (the ball's own shaded side against the sky), faint_min_radiance (linear, along the ball's
  // colour direction)
  double faint_min_contrast = 0.6;
  double faint_min_radiance = 0.3;
  int faint_sides_against = 1;     // of the eight sides' medians, how many may explain a streak's pixel
  double faint_ring_coverage = 0.03;  // a blob whose surround has this mean coverage is part of a larger one
  int faint_max_candidates = 8;     // blobs measured in turn (ChooseBlob's order) until one is a swept disc
  double faint_seed_coverage = 0.08;
  double faint_max_smear = 12.0;
  // Retinal motion (step 7): whether the measurement carries it, the streak's significance, and the
  // anisotropy's noise floors: streak_floor_px2 local pixels squared (the pixel grid's and the
  // renderer's few time samples per pixel) and streak_rel of the disc's own moment rho^2 / 4 (shading
  // and the coverage's tails: a streak is not exactly a swept disc).
  bool retinal_motion = false;
  double streak_sigmas = 3.0;
  double streak_floor_px2 = 0.1;
  double streak_rel = 0.05;
  // streak_fit: the swept cap fitted from the moments' streak (perception/swept_cap_fit.h; about
  // 0.5 ms a streaked frame, so only where the streak is used: retinal_motion needs it), its caps at
  // most streak_spacing_px local pixels apart, at most streak_max_positions of them; a fit with less
  // than streak_inside_fraction of it on the region's pixels gives no streak.
  bool streak_fit = false;
  double streak_spacing_px = 0.35;
  int streak_max_positions = 32;
  double streak_inside_fraction = 0.98;  // of the swept cap on the region's pixels, else no streak
  // What the swept cap does not model (the ball's shading, the coverage's systematic errors, which
  // the residuals take for independent noise): the streak's sigma every way grows by
  // streak_length_share of its length and streak_radius_share of the ball's angular radius.
  double streak_length_share = 0.2;
  double streak_radius_share = 0.25;
  // A streak longer than this many diameters (its middle covered for less than 1 / that of the
  // exposure, fading into the background where the coverage is measured) gives no streak.
  double streak_max_diameters = 2.0;
  NoiseModel noise_model = NoiseModel::kImage;
  NeuralNoiseOptions neural;
  // image: the observer's acuity still limits direction: noise of this spread across the line of sight,
  // the same at every eccentricity, no depth term (0 = none: the image alone).
  double image_acuity_rad = 0.0;

  bool IsValid(std::string* why) const;
};

// Why there is no measurement, or (with one) why its covariance was inflated.
// kSuppressed is the loop's: a frame taken around a saccade (saccadic suppression), never measured.
enum class Reason { kNone, kNoBlob, kTooSmall, kAtBorder, kOutsideGate, kOccluded, kSmeared, kLowSnr, kSuppressed };
// "", "no_blob", "too_small", "at_border", "outside_gate", "occluded", "smeared", "low_snr", "suppressed"
const char* ReasonName(Reason reason);

// What the frame is: the eye pose and time it was taken at, and its index (keys the neural noise).
// An exposure of length exposure_s ending at t_s, during which the eye moved from X_WE_open to X_WE
// (the efference copy), smears the ball: its image is the ball's over the exposure, whose centroid is
// the ball at mid-exposure. Given the exposure, the measurement is made there: at t_s - exposure_s / 2,
// in the eye frame of that instant (the pose interpolated between open and close).
struct FrameInfo {
  FrameInfo() = default;
  FrameInfo(const Eigen::Isometry3d& X_WE_, double t_s_, std::uint64_t frame_index_)
      : X_WE(X_WE_), t_s(t_s_), frame_index(frame_index_) {}
  FrameInfo(const Eigen::Isometry3d& X_WE_, double t_s_, std::uint64_t frame_index_, double exposure_s_,
            const Eigen::Isometry3d& X_WE_open_)
      : X_WE(X_WE_), t_s(t_s_), frame_index(frame_index_), exposure_s(exposure_s_), X_WE_open(X_WE_open_) {}

  Eigen::Isometry3d X_WE = Eigen::Isometry3d::Identity();  // at the frame's instant (shutter close)
  double t_s = 0.0;
  std::uint64_t frame_index = 0;
  double exposure_s = 0.0;
  std::optional<Eigen::Isometry3d> X_WE_open;  // the eye pose at shutter open (with an exposure)
};

// The ball's streak over an exposure (step 7): [d azimuth, d elevation] from one end to the other
// (rad; which end is first the image cannot tell) and its covariance. `resolved` false: too short to
// tell its direction, [0, 0] with a covariance that holds every streak that short.
struct Streak {
  double length_rad = 0.0;  // the length the moments show, sqrt(12 |a|), resolved or not
  Eigen::Vector2d d_azel = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
  bool resolved = false;
};

struct Detection {
  std::optional<BallMeasurement> measurement;        // as the observer sees it (its noise model's)
  std::optional<BallMeasurement> image_measurement;  // as the image shows it: before the observer's noise
  Reason reason = Reason::kNone;
  int blobs = 0;                 // ball-coloured components seen (in the window searched)
  bool gated = false;            // a gate chose the blob
  // The chosen blob (or, with outside_gate, the candidate nearest the gate).
  double area_px = 0.0;          // seen coverage in pixels
  Eigen::Vector2d centre_px{0, 0};  // the fitted cone's axis in the image (else the coverage centroid)
  double radius_px = 0.0;        // sqrt(area / pi)
  double gate_distance = 0.0;    // Mahalanobis distance of the blob's centroid from the gate
  // The cone (valid with a measurement): axis and half-angle in E, and how much of it was seen.
  Eigen::Vector3d axis_E = Eigen::Vector3d::UnitX();
  double rho_rad = 0.0;
  double inside_fraction = 0.0, visible_fraction = 0.0;
  double smear = 0.0;            // streak length beyond a disc, in ball diameters
  double coverage_sigma = 0.0;   // pooled coverage noise of the fit
  Eigen::Matrix3d fit_unit_cov = Eigen::Matrix3d::Zero();  // the fit's (J^T J)^-1 (t_az, t_el, rho)
  double pixel_rad = 0.0;        // local pixel size at the centre
  double snr = 0.0;              // pooled: the fitted cap's matched-filter signal to noise (0: a clean image)
  std::optional<Streak> streak;  // with an exposure, when the ball's coverage was measured
  int binning = 1;               // measured on the image binned this many pixels a side (pixel fields: the image's)
};

class BallDetector {
 public:
  // Precomputes each pixel's ray, footprint and solid angle for this camera (kept by reference).
  BallDetector(const CameraModel& camera, const DetectorOptions& options);
  ~BallDetector();
  BallDetector(BallDetector&&) noexcept;

  Detection Detect(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                   const std::optional<Gate>& gate) const;

  // The pixels a gated detection measures from: the gate's window (columns x .. x + width - 1, rows
  // y .. y + height - 1). Outside it a detection only looks, when the window holds no ball, to tell
  // no_blob from outside_gate; so a frame rendered only there (two eyes' other eye) measures the same.
  struct PixelWindow {
    int x = 0, y = 0, width = 0, height = 0;
  };
  PixelWindow GateWindow(const Gate& gate) const;

  const CameraModel& camera() const;
  const DetectorOptions& options() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace eyecatch::perception
