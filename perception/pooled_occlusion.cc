// The pooled measurement's occlusion check (step 6 of ball_detector.h with a noisy sensor): a ball
// partly behind something in front of it (the hand), told from the pixels alone.
//
// One noisy pixel's coverage traces no outline, so the outline is read wedge by wedge (on a cap of
// kMinRhoPx local pixels or more): the pixels around the fitted cap split into kWedges wedges about its
// axis, each wedge's seen coverage beyond the depth the pass reaches outside the edge (as far inside,
// the cap counts as covered: the edge is all a wedge tells, and the interior's noise would hide it)
//   A_s = sum_i alpha_i Omega_i ,  Var[A_s] = sum_i Var[alpha_i] Omega_i^2
// taken as the wedge of a cap of angular radius rho_s (A_s = dtheta (1 - cos rho_s)), whose edge point
// at the wedge's middle angle stands for that stretch of the outline, with the noise
// sigma_s = sigma_A / (dtheta sin rho). A whole disc puts every edge point on one circle; a stretch
// hidden by something in front pulls its points inside it. The largest circle through the points
// (internal/arc_search.h: circles through triples, admissible only if no point lies beyond one by more
// than its tolerance, kWedgeSigmas sigma_s plus kWedgePx local pixels) decides: its outliers are hidden
// wedges, whose pixels leave the fit (they tell the occluder's shape, not the ball's), the cap is
// refitted to the rest (occluded), its covariance growing as the pixels that inform it fall, and the
// share seen is the visible wedges' coverage over the refitted cap's. No measurement (occluded, seen 0)
// when more than a quarter of the points are off the circle, or when more is seen than the whole cap
// holds, by kExcessShare and 3 sigma: a foreground object whose colour lies
// between the ball's and the background's unmixes as part ball there, and the outline cannot be trusted.
// A pixel whose box's colour is off the plane of the ball's and the background's (ForegroundPixels:
// neither, nor a mix) counts as showing no ball and leaves the fit.

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/units.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {
namespace {

constexpr double kMinRhoPx = 6.0;    // a smaller cap (local pixels) is not checked
constexpr int kWedges = 16;          // around the cap: a stretch of the outline each
constexpr int kMinWedgePixels = 4;   // a wedge with fewer pixels gives no edge point
constexpr double kWedgeSigmas = 3.0; // a wedge's edge this many of its sigmas inside the circle ...
constexpr double kWedgePx = 0.75;    // ... plus this many local pixels (the model's own errors) is hidden
constexpr double kExcessShare = 0.1;  // more seen than this (and 3 sigma) beyond the whole cap: not the ball alone
constexpr double kForegroundChi2 = 25.0;  // chi-square, 1 dof (5 sigma): a box of neither ball nor background

// The seen share of the cap: sum alpha_i Omega_i over the pixels that `see` the ball (not hidden or in
// front of it) over sum alpha_hat_i Omega_i over all the pass's pixels.
double SeenShare(const internal::PooledPass& pass, const std::vector<bool>& see, const CapFit& fit) {
  double seen = 0.0, predicted = 0.0;
  for (std::size_t i = 0; i < pass.samples.size(); ++i) {
    const CoverageSample& px = pass.samples[i];
    if (see[i]) seen += px.alpha * px.solid_angle;
    predicted += CapCoverage(px, fit.axis, fit.rho) * px.solid_angle;
  }
  return predicted > 0 ? seen / predicted : 0.0;
}

// The noise of SeenShare over all pixels: sqrt(sum Var[alpha_i] Omega_i^2) / sum alpha_hat_i Omega_i.
double SeenNoise(const internal::PooledPass& pass, const CapFit& fit) {
  double var = 0.0, predicted = 0.0;
  for (std::size_t i = 0; i < pass.samples.size(); ++i) {
    const CoverageSample& px = pass.samples[i];
    var += pass.var_alpha[i] * px.solid_angle * px.solid_angle;
    predicted += CapCoverage(px, fit.axis, fit.rho) * px.solid_angle;
  }
  return predicted > 0 ? std::sqrt(var) / predicted : INFINITY;
}

// Keeps the pass's pixels whose `keep` is set, in their order.
void KeepPixels(const std::vector<bool>& keep, internal::PooledPass* pass) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) continue;
    pass->samples[n] = pass->samples[i], pass->colour[n] = pass->colour[i], pass->var[n] = pass->var[i];
    pass->bg[n] = pass->bg[i], pass->var_alpha[n] = pass->var_alpha[i], pass->sector[n] = pass->sector[i];
    pass->box[n] = pass->box[i];
    ++n;
  }
  pass->samples.resize(n), pass->colour.resize(n), pass->var.resize(n), pass->bg.resize(n);
  pass->var_alpha.resize(n), pass->sector.resize(n), pass->box.resize(n);
}

// Whether each pixel's box shows a colour that is neither the ball's nor its background's, nor a mix
// of the two: its pooled colour u off the plane of c and G beyond its noise (the sensor's variance
// over the box's pixels, W = box_pixels Sigma^-1),
//   chi^2 = |u - A (A^T W A)^-1 A^T W u|_W^2 > kForegroundChi2 (1 dof),  A = [c G] .
std::vector<bool> ForegroundPixels(const internal::PooledPass& pass, const Eigen::Vector3d& c, const SensorModel& sensor) {
  std::vector<bool> fg(pass.samples.size(), false);
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = c;
  for (std::size_t i = 0; i < fg.size(); ++i) {
    A.col(1) = pass.bg[i];
    const Eigen::Vector3d& u = pass.box[i];
    Eigen::Vector3d w;
    for (int ch = 0; ch < 3; ++ch) w[ch] = pass.box_pixels / std::max(1e-12, sensor.Variance(u[ch]));
    const Eigen::Matrix2d N = A.transpose() * w.asDiagonal() * A;
    if (!(std::abs(N.determinant()) > 1e-12 * N.trace() * N.trace())) continue;
    const Eigen::Vector3d r = u - A * N.inverse() * (A.transpose() * w.cwiseProduct(u));
    fg[i] = r.cwiseProduct(w).dot(r) > kForegroundChi2;
  }
  return fg;
}

// Each wedge's edge point around the cap (its tolerance in OutlineRay::pixel, so that LargestArc's
// tolerance is 1) from the coverage the wedge holds beyond an interior taken as covered, the foreground
// left out; and each pixel's wedge.
struct WedgeEdges {
  std::vector<internal::OutlineRay> points;
  std::vector<int> point_wedge;  // the wedge of each point
  std::vector<int> wedge;        // of each pixel of the pass
};
WedgeEdges EdgesByWedge(const CapFit& fit, const internal::PooledPass& pass, const std::vector<bool>& foreground,
                        double pixel) {
  const int n = kWedges;
  const double dtheta = 2.0 * kPi / n;
  Eigen::Vector3d t1, t2;
  AzElTangents(fit.axis, &t1, &t2);
  // The pass reaches `outer` beyond the cap's edge; as far inside it the cap is taken as covered (the
  // edge's position is all a wedge tells, and the interior's noise would hide it).
  const std::size_t m = pass.samples.size();
  std::vector<double> phi(m);
  double outer = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d r = pass.samples[i].ray.cast<double>();
    phi[i] = std::atan2(fit.axis.cross(r).norm(), fit.axis.dot(r));
    outer = std::max(outer, phi[i] - fit.rho);
  }
  const double rho_in = std::max(0.0, fit.rho - outer);
  WedgeEdges e;
  e.wedge.resize(m);
  std::vector<double> area(static_cast<std::size_t>(n), dtheta * (1.0 - std::cos(rho_in)));
  std::vector<double> var(static_cast<std::size_t>(n), 0.0);
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  for (std::size_t i = 0; i < m; ++i) {
    const CoverageSample& px = pass.samples[i];
    const Eigen::Vector3d r = px.ray.cast<double>();
    const double around = std::atan2(t2.dot(r), t1.dot(r));
    const int s = std::clamp(static_cast<int>((around + kPi) / dtheta), 0, n - 1);
    e.wedge[i] = s;
    if (phi[i] < rho_in || foreground[i]) continue;
    const auto su = static_cast<std::size_t>(s);
    area[su] += px.alpha * px.solid_angle;
    var[su] += pass.var_alpha[i] * px.solid_angle * px.solid_angle;
    ++count[su];
  }
  for (int s = 0; s < n; ++s) {
    const auto su = static_cast<std::size_t>(s);
    if (count[su] < kMinWedgePixels) continue;
    const double rho_s = std::acos(std::clamp(1.0 - area[su] / dtheta, -1.0, 1.0));
    const double mid = -kPi + (s + 0.5) * dtheta;
    const Eigen::Vector3d p = std::cos(rho_s) * fit.axis + std::sin(rho_s) * (std::cos(mid) * t1 + std::sin(mid) * t2);
    const double sigma = std::sqrt(var[su]) / (dtheta * std::max(1e-12, std::sin(fit.rho)));
    e.points.push_back({p, kWedgeSigmas * sigma + kWedgePx * pixel});
    e.point_wedge.push_back(s);
  }
  return e;
}

}  // namespace

internal::PooledCap BallDetector::Impl::PooledOcclusion(const CapFit& fit, const CapFitOptions& fit_options, double pixel,
                                                        internal::PooledPass* pass) const {
  internal::PooledCap cap{fit, 1.0, false};
  if (fit.rho < kMinRhoPx * pixel) return cap;  // a few pixels: its wedges hold no outline
  const std::vector<bool> foreground = ForegroundPixels(*pass, c_ball_.cast<double>(), o_.sensor);
  const WedgeEdges edges = EdgesByWedge(fit, *pass, foreground, pixel);
  const std::vector<internal::OutlineRay>& points = edges.points;
  const auto arc = internal::LargestArc(points, points, fit.axis, 0.25 * fit.rho, 2.5 * fit.rho, 1.0);
  std::vector<bool> all(foreground.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = !foreground[i];
  const double seen_whole = SeenShare(*pass, all, fit);
  // More seen than the cap can hold: something beyond the ball unmixes as part of it (a foreground
  // object whose colour lies between the ball's and the background's). The outline cannot be trusted:
  // no measurement.
  if (!arc) return cap;  // no circle holds every point: nothing to refit to (the verdict's tests stand)
  if (seen_whole > 1.0 + kExcessShare + 3.0 * SeenNoise(*pass, fit)) {
    cap.occluded = true, cap.visible = 0.0;
    return cap;
  }
  if (arc->inliers == static_cast<int>(points.size())) return cap;
  // Hidden beyond a quarter of the outline: too little of it left to tell the circle from the
  // occluder's edge.
  cap.occluded = true, cap.visible = 0.0;
  if (4 * arc->inliers < 3 * static_cast<int>(points.size())) return cap;
  // The points off the largest circle lie inside it (it is admissible): hidden.
  std::vector<bool> hidden(static_cast<std::size_t>(kWedges), false);
  for (std::size_t j = 0; j < points.size(); ++j) {
    hidden[static_cast<std::size_t>(edges.point_wedge[j])] = !internal::OnArc(*arc, points[j], 1.0);
  }
  std::vector<bool> keep(pass->samples.size());
  std::vector<CoverageSample> visible;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    keep[i] = !hidden[static_cast<std::size_t>(edges.wedge[i])] && !foreground[i];
    if (keep[i]) visible.push_back(pass->samples[i]);
  }
  const std::optional<CapFit> refit = FitCap(visible, arc->axis, arc->rho, fit_options);
  if (!refit) return cap;  // too little left to fit: hidden beyond measuring
  // What is seen of it: the visible wedges' coverage.
  const double seen = SeenShare(*pass, keep, *refit);
  cap.fit = *refit, cap.visible = seen, cap.occluded = true;
  KeepPixels(keep, pass);
  return cap;
}

}  // namespace eyecatch::perception
