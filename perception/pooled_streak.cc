// The pooled measurement's streak (pooled_measure.cc; step 3 of ball_detector.h with an exposure): the
// ball's own motion over the exposure, which the efference copy cannot tell, read from the pooled blob's
// elongation (BlobStreak) or from the unmixed coverages' moments (CoverageStreak), the longer deciding.

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

// The streak the unmixed coverages show around the fitted cap: their second moments in the tangent
// plane at its axis, beyond a disc's rho^2 / 4 (the same along every direction), L^2 / 12 along the
// sweep. Each pixel's coverage is noisy but unbiased, so the sums are too; the pooled blob (BlobStreak)
// loses a streak's faint tail to the chroma test, these keep it.
internal::PooledStreak internal::CoverageStreak(const PooledPass& pass, const CapFit& fit) {
  Eigen::Vector3d t_az, t_el;
  AzElTangents(fit.axis, &t_az, &t_el);
  double w = 0.0, var_diff = 0.0, var_cross = 0.0;
  Eigen::Vector2d m1 = Eigen::Vector2d::Zero();
  Eigen::Matrix2d m2 = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < pass.samples.size(); ++i) {
    const CoverageSample& px = pass.samples[i];
    const Eigen::Vector3d r = px.ray.cast<double>();
    const Eigen::Vector2d q(t_az.dot(r) / fit.axis.dot(r), t_el.dot(r) / fit.axis.dot(r));
    const double a = px.alpha * px.solid_angle, v = pass.var_alpha[i] * px.solid_angle * px.solid_angle;
    w += a, m1 += a * q, m2 += a * q * q.transpose();
    // The noise of the moments' anisotropy (m00 - m11, 2 m01) about the cap's centre.
    var_diff += v * std::pow(q.x() * q.x() - q.y() * q.y(), 2), var_cross += v * std::pow(2.0 * q.x() * q.y(), 2);
  }
  internal::PooledStreak s;
  if (!(w > 0)) return s;
  m1 /= w;
  const Eigen::Matrix2d M = m2 / w - m1 * m1.transpose();
  // lmax - lmin = |(m00 - m11, 2 m01)|: noise alone makes it positive, by about its own sigma, which
  // is taken off.
  const double spread = std::hypot(M(0, 0) - M(1, 1), 2.0 * M(0, 1));
  const double noise = std::sqrt(var_diff + var_cross) / w;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  s.length = std::sqrt(12.0 * std::max(0.0, spread - noise));
  s.major = eig.eigenvectors().col(1);
  s.anisotropy = Eigen::Vector2d(M(0, 0) - M(1, 1), 2.0 * M(0, 1));
  s.anisotropy_sigma = std::sqrt(0.5 * (var_diff + var_cross)) / w;
  return s;
}


internal::PooledStreak BallDetector::Impl::BlobStreak(const Components& comps, const Blob& blob, const Eigen::Vector3d& axis,
                                                      int k) const {
  // The blob's second moments in the tangent plane at its mean ray, less the box filter's own spread
  // (its (2k + 1)^2 pixels' footprint there): what is left beyond a disc's isotropic rho^2 / 4 is the
  // sweep, L^2 / 12 along it.
  Eigen::Vector3d t_az, t_el;
  AzElTangents(axis, &t_az, &t_el);
  const Window& lw = comps.labelled;
  double w = 0.0;
  Eigen::Vector2d m1 = Eigen::Vector2d::Zero();
  Eigen::Matrix2d m2 = Eigen::Matrix2d::Zero();
  for (int y = blob.y0; y < blob.y1; ++y) {
    const int* row = comps.labels.ptr<int>(y - lw.y);
    for (int x = blob.x0; x < blob.x1; ++x) {
      if (row[x - lw.x] != blob.label) continue;
      const PixelGeometry& g = At(x, y);
      const Eigen::Vector3d r = g.ray.cast<double>();
      const Eigen::Vector2d q(t_az.dot(r) / axis.dot(r), t_el.dot(r) / axis.dot(r));
      w += g.solid_angle, m1 += g.solid_angle * q, m2 += g.solid_angle * q * q.transpose();
    }
  }
  internal::PooledStreak s;
  if (!(w > 0)) return s;
  m1 /= w;
  Eigen::Matrix2d M = m2 / w - m1 * m1.transpose();
  const auto uv = camera_.RayToPixel(axis);
  if (uv && camera_.IsValidPixel(*uv)) {
    const PixelGeometry& g = At(static_cast<int>(std::lround(uv->x())), static_cast<int>(std::lround(uv->y())));
    const Eigen::Vector2d du(t_az.dot(g.d_du.cast<double>()), t_el.dot(g.d_du.cast<double>()));
    const Eigen::Vector2d dv(t_az.dot(g.d_dv.cast<double>()), t_el.dot(g.d_dv.cast<double>()));
    M -= (std::pow(2 * k + 1, 2) / 12.0) * (du * du.transpose() + dv * dv.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  s.length = std::sqrt(12.0 * std::max(0.0, eig.eigenvalues()[1] - std::max(0.0, eig.eigenvalues()[0])));
  s.major = eig.eigenvectors().col(1);
  return s;
}


}  // namespace eyecatch::perception
