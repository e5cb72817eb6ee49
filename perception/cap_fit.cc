#include "perception/cap_fit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/units.h"

namespace eyecatch::perception {
namespace {

// CDF F and density f at x of the sum of U(-a/2, a/2) and U(-b/2, b/2): a trapezoid of half-widths
// A = (a + b) / 2 (support) and B = |a - b| / 2 (flat top).
void Trapezoid(double x, double a, double b, double* F, double* f) {
  const double A = 0.5 * (a + b), B = 0.5 * std::abs(a - b);
  if (!(A > 1e-15)) {
    *F = x > 0 ? 1.0 : x < 0 ? 0.0 : 0.5;
    *f = 0.0;
    return;
  }
  if (x <= -A) {
    *F = 0.0, *f = 0.0;
    return;
  }
  if (x >= A) {
    *F = 1.0, *f = 0.0;
    return;
  }
  const double h = 1.0 / (A + B), ax = std::abs(x);
  if (ax <= B) {
    *F = 0.5 + h * x;
    *f = h;
    return;
  }
  const double tail = h * (A - ax) * (A - ax) / (2.0 * (A - B));
  *F = x < 0 ? tail : 1.0 - tail;
  *f = h * (A - ax) / (A - B);
}

struct Model {
  double alpha;   // predicted coverage
  double grad[3]; // d alpha / d (delta_az, delta_el, rho)
  bool transitional;
};

// The cap and what every pixel's model needs of it.
struct Cap {
  Eigen::Vector3d a, t_az, t_el;
  double rho, sin_rho, cos_rho, cot_rho, half_inv_sin2;
  Cap(const Eigen::Vector3d& axis, double r) : a(axis), rho(r), sin_rho(std::sin(r)), cos_rho(std::cos(r)) {
    cot_rho = cos_rho / sin_rho;
    half_inv_sin2 = 0.5 / (sin_rho * sin_rho);
    AzElTangents(a, &t_az, &t_el);
  }
};

// The straight-edge model on one footprint (centre c, axes du, dv).
Model EvaluateFootprint(const Eigen::Vector3d& c, const Eigen::Vector3d& du, const Eigen::Vector3d& dv, const Cap& cap) {
  const Eigen::Vector3d& a = cap.a;
  const double cos_phi = a.dot(c);
  const Eigen::Vector3d axc = a.cross(c);
  const double sin_phi = axc.norm();
  // rho - phi without an arctangent: x = sin(rho - phi), and asin x = x + x^3 / 6 to 1e-11 rad for
  // |x| < 0.01; beyond, the footprint (far smaller) is wholly in or out, so the clamp is harmless.
  const double x = cap.sin_rho * cos_phi - cap.cos_rho * sin_phi;
  const bool behind = cap.cos_rho * cos_phi + cap.sin_rho * sin_phi < 0;  // |rho - phi| > pi / 2
  const double rho_minus_phi = behind ? -0.5 * kPi : std::clamp(x + x * x * x / 6.0, -0.5, 0.5);
  Model m{};
  double wu, wv, m_t, ds_daz = 0.0, ds_del = 0.0;
  if (sin_phi > 1e-12) {
    // One division: the unit tangents g (along increasing phi) and t = c x g (along the edge) are
    // (cos_phi c - a) / sin_phi and axc / sin_phi, and only their dot products are needed.
    const double inv = 1.0 / sin_phi;
    const Eigen::Vector3d g = cos_phi * c - a;
    wu = std::abs(g.dot(du)) * inv, wv = std::abs(g.dot(dv)) * inv;
    const double tu = axc.dot(du) * inv, tv = axc.dot(dv) * inv;
    m_t = (tu * tu + tv * tv) * (1.0 / 12.0);
    ds_daz = cap.t_az.dot(c) * inv;
    ds_del = cap.t_el.dot(c) * inv;
  } else {
    wu = du.norm(), wv = dv.norm();
    m_t = (wu * wu + wv * wv) / 24.0;
  }
  const double cot_rho = cap.cot_rho;
  const double s = rho_minus_phi - 0.5 * cot_rho * m_t;
  double F, f;
  Trapezoid(s, wu, wv, &F, &f);
  m.alpha = F;
  m.grad[0] = f * ds_daz;
  m.grad[1] = f * ds_del;
  m.grad[2] = f * (1.0 + m_t * cap.half_inv_sin2);
  m.transitional = f > 0.0;
  return m;
}

// A pixel's coverage: on a cap smaller than a few pixels the straight edge is a poor model of the
// pixel's share, so the footprint is split into k x k sub-pixels (k up to 4, by the cap's size in
// pixels), each modelled alike, and averaged.
Model Evaluate(const CoverageSample& px, const Cap& cap) {
  const Eigen::Vector3d c = px.ray.cast<double>();
  const Eigen::Vector3d du = px.d_du.cast<double>(), dv = px.d_dv.cast<double>();
  const double size2 = std::max(du.squaredNorm(), dv.squaredNorm());
  if (4.0 * size2 <= cap.rho * cap.rho) return EvaluateFootprint(c, du, dv, cap);  // k = 1, without a root
  const double size = std::sqrt(size2);
  const int k = std::clamp(static_cast<int>(std::ceil(2.0 * size / cap.rho)), 1, 4);
  if (k == 1) return EvaluateFootprint(c, du, dv, cap);
  // Skip the split where the cap is far: the whole pixel is outside (or inside) it.
  const double phi = std::atan2(cap.a.cross(c).norm(), cap.a.dot(c));
  if (phi > cap.rho + size || phi < cap.rho - size) return EvaluateFootprint(c, du, dv, cap);
  Model sum{};
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      const double x = (i + 0.5) / k - 0.5, y = (j + 0.5) / k - 0.5;
      const Model m = EvaluateFootprint((c + x * du + y * dv).normalized(), du / k, dv / k, cap);
      sum.alpha += m.alpha;
      for (int q = 0; q < 3; ++q) sum.grad[q] += m.grad[q];
      sum.transitional = sum.transitional || m.transitional;
    }
  }
  const double n = k * k;
  sum.alpha /= n;
  for (int q = 0; q < 3; ++q) sum.grad[q] /= n;
  return sum;
}

// Whether the model gives a pixel exactly 1 (+1, wholly inside the cap) or 0 (-1, wholly outside), from
// the cosine alone (no trigonometry): 0 when it may straddle the edge. A footprint (and each of its
// sub-pixels) lies within m = reach / 2 of its centre, and the model's edge offset is at most
// A + cot(rho) m_t / 2 with A <= reach / 2 and m_t <= reach^2 / 12; a margin of 1e-3 m covers the
// arcsine's series. Then phi < rho - m_in by cos phi > cos rho + m_in sin rho (as cos(rho - m) <=
// cos rho + m sin rho), and phi > rho + m_out by cos phi < cos rho - m_out sin rho - m_out^2 / 2.
int Side(const CoverageSample& px, const Cap& cap) {
  const double cos_phi = cap.a.dot(px.ray.cast<double>());
  const double reach = px.reach;
  const double m_out = 0.5005 * reach, m_in = m_out + cap.cot_rho * reach * reach * (1.0 / 24.0);
  if (cap.rho > m_in && cos_phi > cap.cos_rho + m_in * cap.sin_rho) return 1;
  if (cos_phi < cap.cos_rho - m_out * cap.sin_rho - 0.5 * m_out * m_out) return -1;
  return 0;
}

struct Pass {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double ssr = 0.0;
  int n = 0, hidden = 0;
  double seen = 0.0, predicted = 0.0;  // sum alpha Omega, sum alpha_hat Omega
};

Pass Accumulate(std::span<const CoverageSample> pixels, const Eigen::Vector3d& a, double rho, double trim) {
  const Cap cap(a, rho);
  Pass p;
  for (const CoverageSample& px : pixels) {
    p.seen += static_cast<double>(px.alpha) * px.solid_angle;
    // Wholly inside or outside: the model is exactly 1 or 0 with no gradient, without evaluating it.
    // Known 0 or 1 as well and predicted the same: no information.
    const int side = Side(px, cap);
    if (!px.edge && side != 0 && (side > 0) == (px.alpha > 0.5f)) {
      if (side > 0) p.predicted += px.solid_angle;
      continue;
    }
    Model m{};
    if (side != 0) {
      m.alpha = side > 0 ? 1.0 : 0.0;
    } else {
      m = Evaluate(px, cap);
    }
    p.predicted += m.alpha * px.solid_angle;
    const double r = px.alpha - m.alpha;
    if (!px.edge && r < -trim) {
      ++p.hidden;  // known to show no ball where the cap predicts much: hidden by something in front
      continue;
    }
    if (!m.transitional && !px.edge) continue;  // known 0 or 1, predicted the same: no information
    if (m.transitional) {  // else the gradient is zero
      const Eigen::Vector3d J(m.grad[0], m.grad[1], m.grad[2]);
      p.H += J * J.transpose();
      p.b += J * r;
    }
    p.ssr += r * r;
    ++p.n;
  }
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
  return Evaluate(px, Cap(axis.normalized(), rho)).alpha;
}

std::optional<CapFit> FitCap(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis0, double rho0,
                             const CapFitOptions& o) {
  Eigen::Vector3d a = axis0.normalized();
  double rho = rho0;
  Pass p = Accumulate(pixels, a, rho, o.trim);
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
        const Pass q = Accumulate(pixels, a_new, rho + step[2], o.trim);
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
