// Step 7 of perception/ball_detector.h: the ball's streak over an exposure, first from the anisotropy
// of its coverage's second moments (with the noise of that anisotropy on a clean image), then from the
// swept cap fitted to the coverages from there.

#include <algorithm>
#include <cmath>

#include "perception/internal/detector_impl.h"
#include "perception/swept_cap_fit.h"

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
  if (a > o_.streak_sigmas * sigma_a) {
    // L = sqrt(12 |a|) along half a's angle; |a| and a's angle move by sigma_a / |a| each, so both
    // components of the streak by 6 sigma_a / L.
    const double L = std::sqrt(12.0 * a), phi = 0.5 * std::atan2(anisotropy.y(), anisotropy.x());
    const double sigma_t = 6.0 * sigma_a / L;
    StoreStreak(axis, L, L * Eigen::Vector2d(std::cos(phi), std::sin(phi)),
                Eigen::Matrix2d::Identity() * sigma_t * sigma_t, true, det);
  } else {
    // Every streak up to the longest this anisotropy allows, 3 sigma out.
    const double sigma_t = std::sqrt(12.0 * (a + o_.streak_sigmas * sigma_a)) / 3.0;
    StoreStreak(axis, std::sqrt(12.0 * a), Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * sigma_t * sigma_t,
                false, det);
  }
}

void BallDetector::Impl::FitStreak(std::span<const CoverageSample> samples, const Eigen::Vector3d& axis, double rho,
                                   const Eigen::Vector2d& anisotropy, double pixel, Detection* det) const {
  if (!o_.streak_fit) return;
  const double L0 = std::sqrt(12.0 * anisotropy.norm()), phi = 0.5 * std::atan2(anisotropy.y(), anisotropy.x());
  SweptCapOptions options;
  options.fit = FitOptions(pixel);
  options.spacing_rad = o_.streak_spacing_px * pixel;
  options.max_positions = o_.streak_max_positions;
  const auto fit = FitSweptCap(samples, axis, rho, L0 * Eigen::Vector2d(std::cos(phi), std::sin(phi)), options);
  // A fit that fails, or whose streak runs beyond the pixels measured, says nothing reliable: no
  // streak (the moments', its start, are biased by the tails and the shading).
  // Nor does a streak so long that its middle, covered a diameter's share of the exposure, fades into
  // the background: its faint stretches are not part of the coverage, so the fit would cut it short.
  if (!fit || !(fit->inside_fraction >= o_.streak_inside_fraction) ||
      fit->streak.norm() > o_.streak_max_diameters * 2.0 * fit->rho) {
    det->streak.reset();
    return;
  }
  // Whether the streak is beyond its noise the fit's own covariance says (s is not linear in the image
  // near 0: StreakResolved); what the model misses then adds to its sigma every way.
  const double floor = std::hypot(o_.streak_length_share * fit->streak.norm(), o_.streak_radius_share * fit->rho);
  const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() * floor * floor;
  if (StreakResolved(*fit, o_.streak_sigmas)) {
    StoreStreak(fit->axis, fit->streak.norm(), fit->streak, fit->cov.bottomRightCorner<2, 2>() + F, true, det);
  } else {
    // Every streak up to the longest the fit allows, 3 sigma out.
    const double sigma_t = StreakBound(*fit, o_.streak_sigmas) / o_.streak_sigmas;
    StoreStreak(fit->axis, fit->streak.norm(), Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * sigma_t * sigma_t + F,
                false, det);
  }
}

void BallDetector::Impl::StoreStreak(const Eigen::Vector3d& axis, double length, const Eigen::Vector2d& t,
                                     const Eigen::Matrix2d& C, bool resolved, Detection* det) const {
  // The tangent plane to [az, el]: d az = t_az / cos(el), d el = t_el.
  const double el = std::atan2(axis.z(), std::hypot(axis.x(), axis.y()));
  const Eigen::Matrix2d J = Eigen::Vector2d(1.0 / std::max(0.05, std::cos(el)), 1.0).asDiagonal();
  Streak s;
  s.length_rad = length;
  s.d_azel = J * t;
  s.cov = J * C * J.transpose();
  s.resolved = resolved;
  det->streak = s;
}

}  // namespace eyecatch::perception
