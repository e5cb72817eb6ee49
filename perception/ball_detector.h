#pragma once
// Perception: from one eye image, the camera model that made it and the eye pose of that frame, to an
// eye-frame measurement of the ball with its covariance, or a reason why there is none. It never sees
// the world: only pixels, the camera model, the eye pose, and what the observer knows in advance (the
// ball's colour and size, the estimator's prediction for the gate).
//
// Steps: (1) a pixel is ball-like when its linear chromaticity is near the ball's (shading and shadow
// scale brightness, not chromaticity), with a soft weight for anti-aliased edges; (2) connected
// components; (3) the component that fits the gate (else the largest); (4) its direction is the
// solid-angle-weighted mean of its pixels' rays (the centroid of a spherical cap lies on the ball's
// centre direction, whatever the image warp), its angular radius rho follows from its solid angle
// Omega = 2 pi (1 - cos rho), and its range is R / sin rho; (5) the covariance from the local pixel
// size s(e) at that eccentricity and the blob's edge length L = 2 pi r_px (the estimates average the
// edge pixels' errors): sigma_angle = k s / sqrt(L / 2), sigma_rho = k s / sqrt(L), and
// sigma_range = d^2 cos(rho) / R sigma_rho (it grows with the square of distance), floored by a Weber
// fraction of the range.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/ball_estimate.h"
#include "core/camera_model.h"
#include "core/image.h"
#include "core/measurement.h"

namespace eyecatch::perception {

struct DetectorOptions {
  Eigen::Vector3d ball_color{1.0, 0.45, 0.05};  // linear RGB, known to the observer
  double ball_radius_m = 0.035;                 // known to the observer
  int min_blob_px = 3;
  double angular_noise_px = 0.3;    // k above, in local pixels
  double depth_weber = 0.01;
  double chroma_tolerance = 0.07;   // chromaticity distance at which the weight reaches 0
  double min_brightness = 0.01;     // darker pixels (sum of linear RGB) are not classified
  double gate_sigmas = 4.0;

  bool IsValid(std::string* why) const;
};

enum class NoMeasurement { kNone, kNoBlob, kTooSmall, kAtBorder, kOutsideGate };
const char* ReasonName(NoMeasurement reason);  // "", "no_blob", "too_small", "at_border", "outside_gate"

// Where the estimator expects the ball in this image: pixel position and covariance.
struct Gate {
  Eigen::Vector2d uv;
  Eigen::Matrix2d cov_px;
};

struct Detection {
  std::optional<BallMeasurement> measurement;
  NoMeasurement reason = NoMeasurement::kNone;
  int blobs = 0;                 // ball-coloured components seen
  double area_px = 0.0;          // weighted pixel count of the chosen blob
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 0.0;        // sqrt(area / pi)
};

class BallDetector {
 public:
  // Precomputes each pixel's ray and solid angle for this camera.
  BallDetector(const CameraModel& camera, const DetectorOptions& options);

  Detection Detect(const ImageView<const std::uint8_t>& rgb, const Eigen::Isometry3d& X_WE, double t_s,
                   const std::optional<Gate>& gate) const;

  const CameraModel& camera() const { return camera_; }

 private:
  const CameraModel& camera_;
  DetectorOptions options_;
  Eigen::Vector3d ball_chroma_;
  std::vector<Eigen::Vector3f> rays_;   // unit ray per pixel, row-major
  std::vector<float> solid_angle_;      // steradians per pixel
  std::vector<float> pixel_size_;       // radians per pixel
  float linear_[256];
};

// The gate from the estimate: the predicted centre projected through the camera, its covariance by
// the Jacobian of the projection. nullopt when the prediction leaves the image.
std::optional<Gate> PredictGate(const BallEstimate& estimate, const Eigen::Isometry3d& X_WE, const CameraModel& camera);

}  // namespace eyecatch::perception
