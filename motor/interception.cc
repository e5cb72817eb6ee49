#include "motor/interception.h"

#include <cmath>

namespace eyecatch::motor {
namespace {
constexpr double kStep = 0.005;

Interception At(const BallEstimate& e, double t, const BallisticParams& model) {
  const BallEstimate p = PredictEstimate(e, t, model);
  return {t, p.p_W(), p.v_W(), p.PositionSigma()};
}
}  // namespace

std::optional<Interception> FindInterception(const BallEstimate& e, const Eigen::Vector3d& centre, double radius,
                                             double horizon_s, const BallisticParams& model) {
  auto outside = [&](double t) { return (PredictEstimate(e, t, model).p_W() - centre).norm() > radius; };
  if (!outside(e.t_s)) return std::nullopt;  // already inside: nothing to pierce
  for (double t = e.t_s + kStep; t <= e.t_s + horizon_s + 1e-12; t += kStep) {
    if (outside(t)) continue;
    double lo = t - kStep, hi = t;  // outside at lo, inside at hi
    while (hi - lo > 1e-3) {
      const double mid = 0.5 * (lo + hi);
      (outside(mid) ? lo : hi) = mid;
    }
    return At(e, hi, model);
  }
  return std::nullopt;
}

Interception ClosestApproach(const BallEstimate& e, const Eigen::Vector3d& point, double horizon_s,
                             const BallisticParams& model) {
  double best_t = e.t_s, best_d = INFINITY;
  for (double t = e.t_s; t <= e.t_s + horizon_s + 1e-12; t += kStep) {
    const double d = (PredictEstimate(e, t, model).p_W() - point).norm();
    if (d < best_d) best_d = d, best_t = t;
  }
  return At(e, best_t, model);
}

std::optional<Interception> FindReachableInterception(const BallEstimate& e, const Eigen::Vector3d& shoulder,
                                                      double preferred_m, double reach_m, double horizon_s,
                                                      const BallisticParams& model) {
  if (auto hit = FindInterception(e, shoulder, preferred_m, horizon_s, model)) return hit;
  // Inside the preferred sphere already, or passing outside it: the closest point, if within reach.
  // A path predicted just out of reach but within its own uncertainty of it is taken at the edge of
  // the reach: the throw may well be reachable, and later corrections will tell.
  Interception near = ClosestApproach(e, shoulder, horizon_s, model);
  const Eigen::Vector3d out = near.p_W - shoulder;
  if (near.t_s <= e.t_s || out.norm() > reach_m + 2.0 * near.sigma_m) return std::nullopt;
  if (out.norm() > reach_m) near.p_W = shoulder + out.normalized() * reach_m;
  return near;
}

}  // namespace eyecatch::motor
