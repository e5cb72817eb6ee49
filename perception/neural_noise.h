#pragma once
// The report's "neural" noise model (Eq. 1, after Yeo et al. 2012): what the observer's visual system
// adds on top of what the image shows. Gaussian noise in the eye frame, aligned with the line of sight:
// spatial (across the line of sight) with the spread of the observer's minimum angle of resolution,
// which grows with eccentricity e like the retina's,
//   sigma_spatial(e) = MAR0 (1 + e / E2)                      (MAR0 = perception.acuity_arcmin),
// and depth (along it) a Weber fraction of the range, much larger than the spatial spread,
//   sigma_depth = weber * range .
// In the measurement space z = [azimuth, elevation, range]: R_neural = diag((sigma_spatial / cos el)^2,
// sigma_spatial^2, sigma_depth^2). Apply() draws n ~ N(0, R_neural) from the stream keyed by (seed,
// frame index) (StreamPurpose::kPerceptionNoise), adds it to z and R_neural to z's covariance: one
// frame's noise is the same whichever thread computes it.
// Retinal motion (core/measurement.h), sensed by its own channel: noise of speed_weber times the
// retinal speed, the same along and across the motion (speed discrimination's Weber fraction, 0.06-0.07
// over 0.1-20 deg/s: McKee 1981, Vision Res 21:491), drawn after z's from the same stream.

#include <cstdint>
#include <string>

#include "core/measurement.h"

namespace eyecatch::perception {

struct NeuralNoiseOptions {
  double acuity_rad = 2.908882086657216e-4;  // MAR0: 1 arcmin (20/20)
  double e2_rad = 0.04363323129985824;       // eccentricity at which the spread doubles: 2.5 degrees
  double depth_weber = 0.05;                 // sigma_depth / range
  double speed_weber = 0.065;                // sigma of a retinal motion / its speed
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

class NeuralNoise {
 public:
  explicit NeuralNoise(const NeuralNoiseOptions& options);

  // The covariance the model adds at measurement z (eccentricity from the eye frame's x axis).
  Eigen::Matrix3d Covariance(const Eigen::Vector3d& z) const;
  // The measurement with this frame's noise drawn and its covariance added.
  BallMeasurement Apply(const BallMeasurement& m, std::uint64_t frame_index) const;

  const NeuralNoiseOptions& options() const { return options_; }

 private:
  NeuralNoiseOptions options_;
};

}  // namespace eyecatch::perception
