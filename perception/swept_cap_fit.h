#pragma once
// The ball over an exposure: a cap swept along a streak. A ball moving on the retina during the
// shutter covers each pixel for part of the exposure, so the coverage the image shows is the cap's
// averaged over time (the renderer samples time uniformly, linear motion between its keyframes):
//   alpha_hat(a, rho, s) = integral over tau in [-1/2, 1/2] of cap_coverage(a(tau), rho) d tau,
//   a(tau) = normalise(a + tau (s_az t_az + s_el t_el)),
// with a the axis at mid-exposure, s the streak (rad, in the tangent basis of azimuth and elevation at
// a: core/eye_coordinates.h) and cap_coverage the cap fit's per-pixel model (perception/cap_fit.h). The
// integral is the midpoint rule over `positions` caps spaced at most spacing_rad apart (a fraction of a
// pixel, so each pixel's edge profile is resolved). FitSweptCap fits (a, rho, s) by Gauss-Newton as
// FitCap fits (a, rho), from the coverage's moments, and its covariance is the same pooled
// sigma^2 (J^T W J)^-1, now 5 x 5 over (t_az, t_el, rho, s_az, s_el).
//
// s and -s give the same image (a streak has no arrow): the model is even in s, so near s = 0 its
// Jacobian vanishes with |s| and the streak's sigma grows as 1 / |s|; what the image does measure
// linearly there is the anisotropy a = (s_az^2 - s_el^2, 2 s_az s_el) (|a| = |s|^2, at twice s's
// angle: the second moments' L^2 / 12 (cos 2 phi, sin 2 phi) up to the factor). A noise-driven fit of
// a still ball lands at |s| of a pixel or so with |s| / sigma_s up to 5; |a| / sigma_a stays within
// its 3. So a streak is resolved (a direction worth reporting) when |a| is beyond `sigmas` of its
// sigma (StreakResolved), else all the fit says is a bound on the length (StreakBound).

#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "perception/cap_fit.h"

namespace eyecatch::perception {

struct SweptCapOptions {
  CapFitOptions fit;          // iterations, tolerance, the noise prior, trimming: as the cap's
  double spacing_rad = 0.0;   // the midpoint rule's largest step along the streak (> 0)
  int max_positions = 32;     // and its most caps (a longer streak gets wider steps)
  bool IsValid(std::string* why) const;
};

struct SweptCapFit {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, E: the ball at mid-exposure
  double rho = 0.0;                                   // half-angle (rad)
  Eigen::Vector2d streak = Eigen::Vector2d::Zero();  // (s_az, s_el) in the tangent basis at axis (rad)
  Eigen::Matrix<double, 5, 5> cov = Eigen::Matrix<double, 5, 5>::Zero();  // of (t_az, t_el, rho, s_az, s_el)
  double sigma = 0.0;          // pooled coverage noise
  int edge_pixels = 0;         // pixels with weight
  int hidden_pixels = 0;       // trimmed
  int positions = 0;           // caps of the midpoint rule
  // Of the swept cap's coverage (over the sphere a cap's solid angle: at each instant one cap), the
  // share on the given pixels: below 1 when the streak runs beyond them (the region, the border).
  double inside_fraction = 0.0;
  double rms_residual = 0.0;
  int iterations = 0;
};

// The predicted coverage of one pixel by the swept cap (axis unit).
double SweptCapCoverage(const CoverageSample& px, const Eigen::Vector3d& axis, double rho,
                        const Eigen::Vector2d& streak, int positions);

// From a start (a streak of zero length is started at spacing_rad along azimuth). nullopt when the
// normal equations are singular (too few informative pixels).
std::optional<SweptCapFit> FitSweptCap(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis0,
                                       double rho0, const Eigen::Vector2d& streak0, const SweptCapOptions& options);

// Whether |a| exceeds `sigmas` times its sigma along a (a, its covariance from the fit's by the
// Jacobian 2 [[s_az, -s_el], [s_el, s_az]]).
bool StreakResolved(const SweptCapFit& fit, double sigmas);
// The longest streak the fit allows, `sigmas` out: sqrt(|a| + sigmas sigma_a), sigma_a a's largest.
double StreakBound(const SweptCapFit& fit, double sigmas);

}  // namespace eyecatch::perception
