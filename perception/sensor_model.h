#pragma once
// What the observer knows of its own retina: the sensor's noise, the same model the renderer draws
// from (render's sensor noise: N ~ Poisson(x L) photo-electrons plus Normal(0, sigma_r^2) read noise,
// scaled by 1 / L), so the variance of a pixel's linear value x' around its mean x is
//   Var[x'] = x / L + (sigma_r / L)^2 .
// The detector uses it to decide how far to pool evidence (a ball's chromaticity is lost in the noise
// of one pixel long before the ball is lost in the noise of its whole disc) and to know what noise its
// coverage residuals should show.

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

namespace eyecatch::perception {

struct SensorModel {
  double light_level = 0.0;   // photo-electrons at white per frame; 0 = a noiseless sensor
  double read_noise_e = 0.0;  // electrons RMS

  bool noisy() const { return light_level > 0.0; }
  // Variance of one channel's linear value around its mean x (0 for a noiseless sensor).
  double Variance(double x) const {
    if (!noisy()) return 0.0;
    return std::max(0.0, x) / light_level + std::pow(read_noise_e / light_level, 2);
  }
  // The mean of the value an 8-bit image holds, clamped to [0, 1] (read noise takes a dark pixel below
  // 0, which the image cannot hold): E[clamp(x', 0, 1)] for x' ~ Normal(x, Variance(x)). Dim channels
  // read brighter than they are, by up to sigma_r / (L sqrt(2 pi)) at black.
  double ClampedMean(double x) const;
  // Its inverse on [ClampedMean(0), ClampedMean(1)] (0 below, 1 above): what an average of many pixels
  // of one mean colour says that colour is.
  double Unclamp(double mean) const;
  // Expected RMS distance of one pixel's linear chromaticity rgb / (r + g + b) from its mean, for a
  // pixel of mean linear colour c (first order in the noise).
  double ChromaSigma(const Eigen::Vector3d& c) const;
  bool IsValid(std::string* why) const;
};

}  // namespace eyecatch::perception
