#include "perception/swept_cap_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/units.h"
#include "perception/internal/cap_models.h"

namespace eyecatch::perception {
namespace {

using Matrix5d = Eigen::Matrix<double, 5, 5>;
using Vector5d = Eigen::Matrix<double, 5, 1>;

// The caps of the midpoint rule: the axis at tau_k = (k + 1/2) / n - 1/2 along the streak.
Eigen::Vector3d AxisAt(const Eigen::Vector3d& a, const Eigen::Vector3d& t_az, const Eigen::Vector3d& t_el,
                       const Eigen::Vector2d& s, double tau) {
  return (a + tau * (s.x() * t_az + s.y() * t_el)).normalized();
}
double Tau(int k, int n) { return (k + 0.5) / n - 0.5; }

// Every pixel's swept model: the mean over the caps of the coverage and of its gradient, the streak's
// part weighted by tau (d a(tau) / d s = tau t).
struct SweptModels {
  std::vector<double> alpha;
  std::array<std::vector<double>, 5> grad;
  std::vector<std::uint8_t> transitional;
};

void Model(std::span<const CoverageSample> pixels, const Eigen::Vector3d& a, double rho, const Eigen::Vector2d& s,
           int positions, internal::CapModeller* modeller, SweptModels* out) {
  const std::size_t n = pixels.size();
  out->alpha.assign(n, 0.0);
  for (auto& g : out->grad) g.assign(n, 0.0);
  out->transitional.assign(n, 0);
  Eigen::Vector3d t_az, t_el;
  AzElTangents(a, &t_az, &t_el);
  for (int k = 0; k < positions; ++k) {
    const double tau = Tau(k, positions);
    const Eigen::Vector3d a_k = AxisAt(a, t_az, t_el, s, tau);
    modeller->Evaluate(pixels, a_k, internal::CapTerms(a_k, rho));
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t side = modeller->side(i);
      if (side > 0) out->alpha[i] += 1.0;
      if (side != 0) continue;
      const internal::PixelModel m = modeller->model(i);
      out->alpha[i] += m.alpha;
      for (int q = 0; q < 3; ++q) out->grad[q][i] += m.grad[q];
      out->grad[3][i] += tau * m.grad[0];
      out->grad[4][i] += tau * m.grad[1];
      out->transitional[i] |= static_cast<std::uint8_t>(m.transitional);
    }
  }
  const double inv = 1.0 / positions;
  for (std::size_t i = 0; i < n; ++i) {
    out->alpha[i] *= inv;
    for (auto& g : out->grad) g[i] *= inv;
  }
}

struct Pass {
  Matrix5d H = Matrix5d::Zero();
  Vector5d b = Vector5d::Zero();
  double ssr = 0.0;
  int n = 0, hidden = 0;
  double cost(double trim) const { return ssr + hidden * trim * trim; }  // a trimmed pixel: a residual of `trim`
};

// The normal equations, with the cap fit's weights: a measured-edge pixel always counts, a pixel known
// to show no ball where the model predicts much is hidden, and one known 0 or 1 counts only where the
// model's edge crosses it.
Pass Accumulate(std::span<const CoverageSample> pixels, const SweptModels& m, double trim) {
  Pass p;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const CoverageSample& px = pixels[i];
    const double r = px.alpha - m.alpha[i];
    if (!px.edge && r < -trim) {
      ++p.hidden;
      continue;
    }
    if (!px.edge && !m.transitional[i]) continue;
    Vector5d j;
    for (int q = 0; q < 5; ++q) j[q] = m.grad[q][i];
    p.H.selfadjointView<Eigen::Lower>().rankUpdate(j);
    p.b += j * r;
    p.ssr += r * r;
    ++p.n;
  }
  p.H = p.H.selfadjointView<Eigen::Lower>();
  return p;
}

bool Solvable(const Eigen::LDLT<Matrix5d>& ldlt, const Matrix5d& H) {
  return ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > 1e-12 * H.trace();
}

int Positions(double length, const SweptCapOptions& o) {
  return std::clamp(static_cast<int>(std::ceil(length / o.spacing_rad)) + 1, 2, o.max_positions);
}

struct State {
  Eigen::Vector3d a;
  double rho;
  Eigen::Vector2d s;
};

State Moved(const State& x, const Vector5d& step) {
  Eigen::Vector3d t_az, t_el;
  AzElTangents(x.a, &t_az, &t_el);
  return {(x.a + step[0] * t_az + step[1] * t_el).normalized(), x.rho + step[2], x.s + step.tail<2>()};
}

// Gauss-Newton with step halving at a fixed number of caps; returns the last pass (at *x).
Pass Iterate(std::span<const CoverageSample> pixels, int positions, const SweptCapOptions& o, State* x, int* iterations,
             internal::CapModeller* modeller, SweptModels* models) {
  Model(pixels, x->a, x->rho, x->s, positions, modeller, models);
  Pass p = Accumulate(pixels, *models, o.fit.trim);
  for (int it = 0; it < o.fit.max_iterations; ++it) {
    ++*iterations;
    const Eigen::LDLT<Matrix5d> ldlt(p.H);
    if (!Solvable(ldlt, p.H)) return p;
    Vector5d step = ldlt.solve(p.b);
    bool accepted = false;
    for (int half = 0; half < 5 && !accepted; ++half) {
      const State y = Moved(*x, step);
      if (y.rho > 0.0 && y.rho < 0.5 * kPi) {
        Model(pixels, y.a, y.rho, y.s, positions, modeller, models);
        const Pass q = Accumulate(pixels, *models, o.fit.trim);
        if (q.cost(o.fit.trim) <= p.cost(o.fit.trim) * (1 + 1e-12)) {
          *x = y, p = q, accepted = true;
        }
      }
      if (!accepted) step *= 0.5;
    }
    if (!accepted || step.head<3>().norm() + step.tail<2>().norm() < o.fit.tolerance_rad) break;
  }
  return p;
}

}  // namespace

bool SweptCapOptions::IsValid(std::string* why) const {
  if (!fit.IsValid(why)) return false;
  if (!(spacing_rad > 0)) {
    if (why) *why = "spacing_rad must be > 0";
    return false;
  }
  if (max_positions < 2) {
    if (why) *why = "max_positions must be >= 2";
    return false;
  }
  return true;
}

double SweptCapCoverage(const CoverageSample& px, const Eigen::Vector3d& axis, double rho,
                        const Eigen::Vector2d& streak, int positions) {
  const Eigen::Vector3d a = axis.normalized();
  Eigen::Vector3d t_az, t_el;
  AzElTangents(a, &t_az, &t_el);
  double sum = 0.0;
  for (int k = 0; k < positions; ++k) {
    const Eigen::Vector3d a_k = AxisAt(a, t_az, t_el, streak, Tau(k, positions));
    sum += internal::ModelPixel(px, a_k, internal::CapTerms(a_k, rho)).alpha;
  }
  return sum / positions;
}

std::optional<SweptCapFit> FitSweptCap(std::span<const CoverageSample> pixels, const Eigen::Vector3d& axis0,
                                       double rho0, const Eigen::Vector2d& streak0, const SweptCapOptions& o) {
  // A zero streak has no gradient along it (the model is even in s): start a step out.
  State x{axis0.normalized(), rho0, streak0.norm() >= o.spacing_rad ? streak0 : Eigen::Vector2d(o.spacing_rad, 0.0)};
  thread_local internal::CapModeller modeller;
  thread_local SweptModels models;
  modeller.Reset(pixels);
  int iterations = 0, positions = Positions(x.s.norm(), o);
  Pass p = Iterate(pixels, positions, o, &x, &iterations, &modeller, &models);
  // The streak may have grown beyond what its caps resolve: once more with enough of them.
  if (const int needed = Positions(x.s.norm(), o); needed > positions) {
    positions = needed;
    p = Iterate(pixels, positions, o, &x, &iterations, &modeller, &models);
  }
  const Eigen::LDLT<Matrix5d> ldlt(p.H);
  if (p.n < 5 || !Solvable(ldlt, p.H)) return std::nullopt;
  SweptCapFit fit;
  fit.axis = x.a, fit.rho = x.rho, fit.streak = x.s;
  fit.iterations = iterations, fit.positions = positions;
  fit.edge_pixels = p.n, fit.hidden_pixels = p.hidden;
  fit.rms_residual = std::sqrt(p.ssr / p.n);
  const double dof = std::max(0, p.n - 5);
  const double prior = o.fit.prior_dof * o.fit.prior_sigma * o.fit.prior_sigma;
  fit.sigma = std::sqrt((prior + p.ssr) / std::max(1.0, o.fit.prior_dof + dof));
  fit.cov = fit.sigma * fit.sigma * ldlt.solve(Matrix5d::Identity());
  Model(pixels, x.a, x.rho, x.s, positions, &modeller, &models);  // the last pass tried may have been refused
  double held = 0.0;
  for (std::size_t i = 0; i < pixels.size(); ++i) held += models.alpha[i] * pixels[i].solid_angle;
  fit.inside_fraction = held / (2.0 * kPi * (1.0 - std::cos(x.rho)));  // the time-mean covers one cap's worth
  return fit;
}

namespace {
// The anisotropy a of a fit's streak and its covariance.
void Anisotropy(const SweptCapFit& fit, Eigen::Vector2d* a, Eigen::Matrix2d* C_a) {
  const Eigen::Vector2d s = fit.streak;
  *a = Eigen::Vector2d(s.x() * s.x() - s.y() * s.y(), 2.0 * s.x() * s.y());
  Eigen::Matrix2d J;
  J << 2.0 * s.x(), -2.0 * s.y(), 2.0 * s.y(), 2.0 * s.x();
  *C_a = J * fit.cov.bottomRightCorner<2, 2>() * J.transpose();
}
}  // namespace

bool StreakResolved(const SweptCapFit& fit, double sigmas) {
  Eigen::Vector2d a;
  Eigen::Matrix2d C_a;
  Anisotropy(fit, &a, &C_a);
  const double n = a.norm();
  return n > 0 && n * n > sigmas * std::sqrt(a.dot(C_a * a));  // |a| > sigmas sqrt(u' C u), u = a / |a|
}

double StreakBound(const SweptCapFit& fit, double sigmas) {
  Eigen::Vector2d a;
  Eigen::Matrix2d C_a;
  Anisotropy(fit, &a, &C_a);
  return std::sqrt(a.norm() + sigmas * std::sqrt(C_a.eigenvalues().real().maxCoeff()));
}

}  // namespace eyecatch::perception
