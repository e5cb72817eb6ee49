#include "perception/cap_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/units.h"
#include "perception/internal/cap_models.h"

namespace eyecatch::perception {
namespace {

struct Pass {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double ssr = 0.0;
  int n = 0, hidden = 0;
  double seen = 0.0, predicted = 0.0;  // sum alpha Omega, sum alpha_hat Omega
};

Pass Accumulate(std::span<const CoverageSample> pixels, const Eigen::Vector3d& a, double rho, double trim,
                internal::CapModeller* modeller) {
  modeller->Evaluate(pixels, a, internal::CapTerms(a, rho));
  // The sums in the pixels' order, in scalar locals (Eigen's J J^T would go through a temporary on the stack, and the
  // returned Pass would keep them in memory): the same products and sums, element by element.
  double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0, b0 = 0, b1 = 0, b2 = 0;
  double ssr = 0.0, predicted = 0.0;
  int n = 0, hidden = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const CoverageSample& px = pixels[i];
    const int side = modeller->side(i);
    // Known 0 or 1 as well and predicted the same: no information.
    if (!px.edge && side != 0 && (side > 0) == (px.alpha > 0.5f)) {
      if (side > 0) predicted += px.solid_angle;
      continue;
    }
    internal::PixelModel m{};
    if (side != 0) {
      m.alpha = side > 0 ? 1.0 : 0.0;
    } else {
      m = modeller->model(i);
    }
    predicted += m.alpha * px.solid_angle;
    const double r = px.alpha - m.alpha;
    if (!px.edge && r < -trim) {
      ++hidden;  // known to show no ball where the cap predicts much: hidden by something in front
      continue;
    }
    if (!m.transitional && !px.edge) continue;  // known 0 or 1, predicted the same: no information
    if (m.transitional) {  // else the gradient is zero
      const double j0 = m.grad[0], j1 = m.grad[1], j2 = m.grad[2];
      h00 += j0 * j0, h01 += j0 * j1, h02 += j0 * j2, h11 += j1 * j1, h12 += j1 * j2, h22 += j2 * j2;
      b0 += j0 * r, b1 += j1 * r, b2 += j2 * r;
    }
    ssr += r * r;
    ++n;
  }
  Eigen::Matrix3d H;
  H << h00, h01, h02, h01, h11, h12, h02, h12, h22;
  const Eigen::Vector3d b(b0, b1, b2);
  Pass p;
  p.H = H, p.b = b, p.ssr = ssr, p.n = n, p.hidden = hidden;
  p.seen = modeller->seen(), p.predicted = predicted;
  return p;
}

}  // namespace

bool CapFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(prior_sigma > 0)) return fail("prior_sigma must be > 0");
  if (!(prior_dof >= 0)) return fail("prior_dof must be >= 0");
  if (!(trim > 0)) return fail("trim must be > 0");
  return true;
}

void AzElTangents(const Eigen::Vector3d& dir, Eigen::Vector3d* t_az, Eigen::Vector3d* t_el) {
  const Eigen::Vector3d d = dir.normalized();
  const double az = std::atan2(d.y(), d.x()), el = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  *t_az = Eigen::Vector3d(-std::sin(az), std::cos(az), 0.0);
  *t_el = Eigen::Vector3d(-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el));
}

double CapCoverage(const CoverageSample& px, const Eigen::Vector3d& axis, double rho) {
  const Eigen::Vector3d a = axis.normalized();
  return internal::ModelPixel(px, a, internal::CapTerms(a, rho)).alpha;
}

std::optional<CapFit> FitCap(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis0, double rho0,
                             const CapFitOptions& o) {
  Eigen::Vector3d a = axis0.normalized();
  double rho = rho0;
  // Kept per thread across fits (a detection fits once or twice: allocating would cost more than a pass).
  thread_local internal::CapModeller modeller;
  modeller.Reset(pixels);
  Pass p = Accumulate(pixels, a, rho, o.trim, &modeller);
  auto moved = [](const Eigen::Vector3d& axis, const Eigen::Vector3d& step) {
    Eigen::Vector3d t_az, t_el;
    AzElTangents(axis, &t_az, &t_el);
    return Eigen::Vector3d((axis + step[0] * t_az + step[1] * t_el).normalized());
  };
  int it = 0;
  while (it < o.max_iterations) {
    ++it;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(p.H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * p.H.trace())) return std::nullopt;
    Eigen::Vector3d step = ldlt.solve(p.b);
    if (step.norm() < o.tolerance_rad && rho + step[2] > 0.0) {
      // Converged: take the last small step; the linearisation (and so the covariance) holds there.
      a = moved(a, step);
      rho += step[2];
      break;
    }
    // Step halving keeps Gauss-Newton from overshooting on a poor start (and rho inside (0, pi/2)).
    bool accepted = false;
    for (int half = 0; half < 5 && !accepted; ++half) {
      if (rho + step[2] > 0.0 && rho + step[2] < 0.5 * kPi) {
        const Eigen::Vector3d a_new = moved(a, step);
        const Pass q = Accumulate(pixels, a_new, rho + step[2], o.trim, &modeller);
        // Compare like with like: a trimmed pixel counts as a residual of size `trim`.
        const double cost_old = p.ssr + p.hidden * o.trim * o.trim, cost_new = q.ssr + q.hidden * o.trim * o.trim;
        if (cost_new <= cost_old * (1 + 1e-12)) {
          a = a_new;
          rho += step[2];
          p = q;
          accepted = true;
        }
      }
      step *= 0.5;
    }
    if (!accepted) break;  // no descent along the Gauss-Newton direction: at the minimum
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(p.H);
  if (p.n < 3 || ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * p.H.trace())) {
    return std::nullopt;
  }
  CapFit fit;
  fit.axis = a;
  fit.rho = rho;
  fit.iterations = it;
  fit.edge_pixels = p.n;
  fit.hidden_pixels = p.hidden;
  fit.rms_residual = std::sqrt(p.ssr / p.n);
  const double dof = std::max(0, p.n - 3);
  fit.sigma = std::sqrt((o.prior_dof * o.prior_sigma * o.prior_sigma + p.ssr) / std::max(1.0, o.prior_dof + dof));
  fit.unit_cov = ldlt.solve(Eigen::Matrix3d::Identity());
  fit.cov = fit.sigma * fit.sigma * fit.unit_cov;
  const double cap = 2.0 * kPi * (1.0 - std::cos(rho));
  fit.inside_fraction = p.predicted / cap;
  fit.visible_fraction = p.predicted > 0 ? p.seen / p.predicted : 0.0;
  return fit;
}

}  // namespace eyecatch::perception
