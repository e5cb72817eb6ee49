#pragma once
// The ball's image on the view sphere is a spherical cap: the cone of rays from the eye tangent to the
// ball, axis a along the ball centre, half-angle rho = asin(R / d) (exact in perspective, whatever the
// camera's warp). FitCap fits that cone to the pixels around a blob: each pixel's observed coverage
// alpha_i (the fraction of it the ball covers, from the image) against the coverage the cap predicts,
// by Gauss-Newton on
//   min over (a, rho) of  sum_i w_i (alpha_i - alpha_hat_i(a, rho))^2 .
// Only pixels near the outline carry information, so this is the outline taken back through the camera
// model to rays with a cone fitted to them, using the soft edge rather than a thresholded contour
// (which would be biased inwards by about 1/(24 r) pixels on a blob of radius r).
//
// The predicted coverage of a pixel (centre ray c, footprint d_du, d_dv: the derivatives of the ray
// along the pixel axes, from the camera model) at signed angular depth s = rho - angle(c, a) inside
// the cap's edge: the footprint projected on the edge normal g is a trapezoid of half-widths
// (w_u +- w_v) / 2 with w_u = |g . d_du|, w_v = |g . d_dv|, whose CDF gives the covered fraction of a
// straight edge; the edge's curvature cot(rho) moves it by the footprint's second moment m_t along the
// edge tangent:
//   alpha_hat = F_trapezoid(s - cot(rho) m_t / 2),   m_t = ((t . d_du)^2 + (t . d_dv)^2) / 12 .
// (A unit pixel on a disc of radius 1 px: 0.458 against the exact 0.457.)
//
// Robustness: pixels known to show no ball (beyond the measured edge band) where the cap predicts
// much (alpha_hat_i > trim) are what an occluder leaves; they get no weight (iteratively), so the
// visible outline alone decides. Measured edge pixels are never trimmed (a poor start could otherwise
// lock itself in). Pixels outside the image are simply absent. The fit reports how much of the predicted cap
// lies on the given pixels and how much of that is seen (inside_fraction, visible_fraction).
//
// Covariance: Cov(t_az, t_el, rho) = sigma^2 (J^T W J)^-1 with the pooled coverage noise
//   sigma^2 = (nu0 sigma0^2 + sum_i w_i r_i^2) / (nu0 + n - 3)
// over the n pixels in the edge band: a prior (nu0 pseudo-pixels of noise sigma0) that the residuals
// of this very blob revise upwards when they are worse (texture, noise, a smeared or cut blob) and
// cannot push below what a handful of pixels could prove. The tangent directions are those of
// azimuth and elevation at the axis (core/eye_coordinates.h), in radians on the sphere.

#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

namespace eyecatch::perception {

// One pixel of the fit.
struct CoverageSample {
  Eigen::Vector3f ray;          // unit centre ray in E
  Eigen::Vector3f d_du, d_dv;   // derivative of the ray along the pixel axes (rad per pixel)
  float solid_angle = 0.0f;     // steradians
  float alpha = 0.0f;           // observed coverage (not clamped: noise is two-sided)
  bool edge = false;            // in the band where coverage was measured (not known 0 or 1)
  float reach = 0.0f;           // |d_du| + |d_dv|: how far the footprint reaches from its centre (rad)
};

struct CapFitOptions {
  int max_iterations = 6;
  double tolerance_rad = 1e-6;   // stop when the step is below this (the detector: 0.005 pixel)
  double prior_sigma = 0.1;      // sigma0: coverage noise of one pixel, before looking
  double prior_dof = 8.0;        // nu0: how many pixels' worth of evidence the prior is
  double trim = 0.5;             // coverage deficit beyond which a pixel is taken as hidden
  bool IsValid(std::string* why) const;
};

struct CapFit {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, E
  double rho = 0.0;                                   // half-angle (rad)
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();      // of (t_az, t_el, rho), rad^2: sigma^2 (J^T W J)^-1
  Eigen::Matrix3d unit_cov = Eigen::Matrix3d::Zero(); // (J^T W J)^-1: per unit coverage variance
  double sigma = 0.0;          // pooled coverage noise
  int edge_pixels = 0;         // pixels with weight in the band
  int hidden_pixels = 0;       // trimmed: much less ball than predicted
  // Of the predicted cap, the part that lies on the given pixels (inside the image: 1 unless the cap
  // is cut by the image border), and of that part, the coverage actually seen (1 unless occluded).
  double inside_fraction = 0;  // sum alpha_hat_i Omega_i / (2 pi (1 - cos rho))
  double visible_fraction = 0; // sum alpha_i Omega_i / sum alpha_hat_i Omega_i
  double rms_residual = 0;     // over the edge pixels with weight
  int iterations = 0;
};

// The predicted coverage of one pixel by the cap (axis unit).
double CapCoverage(const CoverageSample& px, const Eigen::Vector3d& axis, double rho);

// nullopt when the normal equations are singular (too few informative pixels).
std::optional<CapFit> FitCap(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis0, double rho0,
                             const CapFitOptions& options);

// The unit tangents of increasing azimuth and elevation at a direction (the basis of CapFit::cov).
void AzElTangents(const Eigen::Vector3d& dir, Eigen::Vector3d* t_az, Eigen::Vector3d* t_el);

}  // namespace eyecatch::perception
