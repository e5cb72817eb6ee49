#include "motor/vergence.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace eyecatch::motor {

Vergence::Vergence(const VergenceOptions& options, double depth_m) : options_(options) {
  EYECATCH_CHECK(options.time_constant_s >= 0 && options.near_m > 0, "vergence options out of range");
  inverse_depth_ = Clamped(1.0 / depth_m);
}

double Vergence::Clamped(double inverse_depth) const {
  return std::clamp(inverse_depth, 0.0, 1.0 / options_.near_m);
}

void Vergence::Step(double target_depth_m, double dt) {
  const double target = Clamped(target_depth_m > 0 ? 1.0 / target_depth_m : 1.0 / options_.near_m);
  const double keep = options_.time_constant_s > 0 ? std::exp(-dt / options_.time_constant_s) : 0.0;
  inverse_depth_ = target + (inverse_depth_ - target) * keep;
}

Eigen::Vector3d OtherEyeDirection(const Eigen::Vector3d& dominant_centre_W, const Eigen::Vector3d& dominant_dir_W,
                                  const Eigen::Vector3d& other_centre_W, double depth_m) {
  if (!std::isfinite(depth_m)) return dominant_dir_W.normalized();
  const Eigen::Vector3d fixation = dominant_centre_W + depth_m * dominant_dir_W.normalized();
  return (fixation - other_centre_W).normalized();
}

}  // namespace eyecatch::motor
