// Step 7 of perception/ball_detector.h: the ball's streak over an exposure from the anisotropy of its
// coverage's second moments, and the noise of that anisotropy on a clean image.

#include <algorithm>
#include <cmath>

#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

double internal::CleanAnisotropySigma(const CoveredPixels& covered, const Eigen::Vector3d& axis, double omega,
                                      double sigma_alpha) {
  if (!(omega > 0)) return 0.0;
  Eigen::Vector3d t_az, t_el;
  AzElTangents(axis, &t_az, &t_el);
  // Only the band's coverage is noisy (the interior is 1): each band pixel's alpha Omega q q^T moves
  // by its alpha's noise.
  double var_diff = 0.0, var_cross = 0.0;
  for (std::size_t k = 0; k < covered.size(); ++k) {
    if (covered.omega2[k] == 0.0) continue;
    const Eigen::Vector3d r(covered.plane[0][k], covered.plane[1][k], covered.plane[2][k]);
    const double ar = axis.dot(r), q0 = t_az.dot(r) / ar, q1 = t_el.dot(r) / ar;
    var_diff += covered.omega2[k] * std::pow(q0 * q0 - q1 * q1, 2);
    var_cross += covered.omega2[k] * std::pow(2.0 * q0 * q1, 2);
  }
  return sigma_alpha * std::sqrt(0.5 * (var_diff + var_cross)) / omega;
}

void BallDetector::Impl::SetStreak(const Eigen::Vector3d& axis, double rho, const Eigen::Vector2d& anisotropy,
                                   double sigma, double pixel, Detection* det) const {
  const double a = anisotropy.norm();
  const double sigma_a = std::sqrt(sigma * sigma + std::pow(o_.streak_floor_px2 * pixel * pixel, 2) +
                                   std::pow(o_.streak_rel * 0.25 * rho * rho, 2));
  Streak s;
  s.length_rad = std::sqrt(12.0 * a);
  Eigen::Vector2d t = Eigen::Vector2d::Zero();  // in the tangent plane (t_az, t_el) at the axis
  double sigma_t = 0.0;
  if (a > o_.streak_sigmas * sigma_a) {
    // L = sqrt(12 |a|) along half a's angle; |a| and a's angle move by sigma_a / |a| each, so both
    // components of the streak by 6 sigma_a / L.
    const double L = std::sqrt(12.0 * a), phi = 0.5 * std::atan2(anisotropy.y(), anisotropy.x());
    t = L * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    sigma_t = 6.0 * sigma_a / L;
    s.resolved = true;
  } else {
    // Every streak up to the longest this anisotropy allows, 3 sigma out.
    sigma_t = std::sqrt(12.0 * (a + o_.streak_sigmas * sigma_a)) / 3.0;
  }
  // The tangent plane to [az, el]: d az = t_az / cos(el), d el = t_el.
  const double el = std::atan2(axis.z(), std::hypot(axis.x(), axis.y()));
  const double inv_cos = 1.0 / std::max(0.05, std::cos(el));
  s.d_azel = Eigen::Vector2d(t.x() * inv_cos, t.y());
  s.cov = Eigen::Vector2d(sigma_t * sigma_t * inv_cos * inv_cos, sigma_t * sigma_t).asDiagonal();
  det->streak = s;
}

}  // namespace eyecatch::perception
