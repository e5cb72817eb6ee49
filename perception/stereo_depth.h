#pragma once
// Depth from two eyes: the ball's centre triangulated from the dominant eye's and the other eye's
// measurements (each a direction in its own eye frame, from its own image and camera model), and
// that range fused with the dominant eye's range from size.
//
// Geometry. Eye centres o1 (dominant) and o2, unit directions d1, d2 to the ball's centre (world).
// The baseline b = o2 - o1 and d1 span the epipolar plane, normal n = (b x d1) / |b x d1|. The range
// along d1 is the parameter r of the point of d1's line closest to d2's line,
//   r = ((d1.d2)(d2.w) - d1.w) / (1 - (d1.d2)^2),   w = o1 - o2,
// which for a ball straight ahead at distance r >> |b| is r ~ |b| / gamma, gamma the angle between
// d1 and d2 (the ball's disparity from infinity). Its uncertainty comes from the directions' errors
// within the epipolar plane (horizontal disparity) and, for a person, from stereo acuity:
//   var r = (dr/dth1)^2 s1^2 + (dr/dth2)^2 (s2^2 + acuity^2),   dr/dth ~ r^2 / |b|,
// where s_i^2 = u_i' Sigma_i u_i is eye i's angular variance along u_i = n x d_i (from its measurement
// covariance), dr/dth_i by central differences of the exact r. So at 2 m with 63 mm between the eyes
// and 30 arcsec, sigma_r = 4 m^2 x 1.45e-4 / 0.063 m = 9 mm, against 10 cm from size at a 5% Weber
// fraction. The acuity's draw n ~ N(0, acuity^2) turns d2 about n; it comes from the stream keyed by
// (seed, frame index) (StreamPurpose::kStereoNoise), so a frame's noise is the same on any thread.
//
// The two detections are the same ball only if their lines nearly meet: the gap between them along n
// (vertical disparity), over its sigma from the same covariances, must stay below max_vertical_sigmas;
// otherwise, or when the lines are near parallel (the ball beyond where disparity tells anything, a
// zero baseline) or meet behind an eye, there is no stereo range and the dominant eye's own stands.
//
// Fusion by inverse variance (the cues independent): with w = var_d / (var_s + var_d),
//   r = w r_size + (1 - w) r_disparity,   var r = var_s var_d / (var_s + var_d),
// and the range's covariance with azimuth and elevation scaled by w.

#include <cstdint>
#include <optional>
#include <string>

#include "core/measurement.h"

namespace eyecatch::perception {

struct StereoOptions {
  double acuity_rad = 0.0;            // disparity noise the observer adds (a person's stereo acuity); 0: none
  double max_vertical_sigmas = 4.0;   // how far apart the two lines of sight may pass, in sigmas
  double min_disparity_sigmas = 1.0;  // disparity (from infinity) below this many sigmas tells nothing
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

// Why a pair of measurements gives no stereo range.
enum class StereoFailure {
  kParallel,  // the lines of sight do not converge measurably (far ball, no baseline)
  kBehind,    // they meet behind an eye
  kMismatch,  // they pass too far apart to be the same ball
};

struct StereoRange {
  double range_m = 0.0;        // from the dominant eye's centre along its line of sight
  double sigma_m = 0.0;
  double disparity_rad = 0.0;  // angle between the two lines of sight (noise included)
  double vertical_sigmas = 0.0;
};

struct StereoResult {
  std::optional<StereoRange> range;
  StereoFailure failure = StereoFailure::kParallel;  // when there is no range
};

// Both measurements as the images show them (Detection::image_measurement), each with its eye pose.
StereoResult TriangulateRange(const BallMeasurement& dominant, const BallMeasurement& other,
                              const StereoOptions& options, std::uint64_t frame_index);

// The measurement `m` with its range fused with the stereo range.
BallMeasurement FuseRange(const BallMeasurement& m, const StereoRange& stereo);

}  // namespace eyecatch::perception
