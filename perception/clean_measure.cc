// The detector on a clean image: steps 3-6 of ball_detector.h for the chosen blob, one function each,
// in the order Measure calls them:
//   MeasureRegion    (3) the region of interest and the coverage over it (internal/edge_coverage.h)
//   BandBox               the box of the band: the pixels within 2 px of the blob
//   CollectPixels    (4) the box's pixels in one pass: covered, the fit's, the outline, the inner ring
//   CoverageMoments       the seen solid angle and area, and the first cap from them
//   CoverageElongation    the second moments in the tangent plane: the streak the blob shows
//   FitCap, Fractions     the cap fitted to the coverages, and how much of it is inside and seen
//   RefitToLargestArc (6) the occlusion check: the cap refitted to the outline's largest circular arc
//   CleanCovariance  (5) the fit's covariance with its floors and a sweep's inflation
//   CleanVerdict     (6) the honest-failure verdict: none, or the covariance inflated, with the reason
// The thresholds are DetectorOptions' (ball_detector.h). Every sum runs over the box in its row order:
// the order fixes the bits of the result.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/float_math.h"
#include "core/units.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

using internal::PixelGeometry;
using internal::Window;

namespace {

// Each covered pixel's share of the second moments in the tangent plane (t_az, t_el) at the axis: its
// weight alpha Omega times its centre's (gnomonic) position q q^T plus its footprint's own spread
// (F F^T / 12, F its axes in the plane). A lane per pixel (the divisions are most of the work); the
// same operations in the same order as with Eigen (x . y = (x0 y0 + x1 y1) + x2 y2).
EYECATCH_SIMD_CLONES
void ElongationKernel(int n, const double* __restrict a, const double* __restrict ta, const double* __restrict te,
                      const float* __restrict const* plane, const double* __restrict wa, double* __restrict t00,
                      double* __restrict t01, double* __restrict t11) {
  const float *rx = plane[0], *ry = plane[1], *rz = plane[2], *ux = plane[3], *uy = plane[4], *uz = plane[5];
  const float *vx = plane[6], *vy = plane[7], *vz = plane[8];
  for (int k = 0; k < n; ++k) {
    const double r0 = rx[k], r1 = ry[k], r2 = rz[k], u0 = ux[k], u1 = uy[k], u2 = uz[k];
    const double v0 = vx[k], v1 = vy[k], v2 = vz[k];
    const double ar = (a[0] * r0 + a[1] * r1) + a[2] * r2;
    const double q0 = ((ta[0] * r0 + ta[1] * r1) + ta[2] * r2) / ar, q1 = ((te[0] * r0 + te[1] * r1) + te[2] * r2) / ar;
    const double fu0 = (ta[0] * u0 + ta[1] * u1) + ta[2] * u2, fu1 = (te[0] * u0 + te[1] * u1) + te[2] * u2;
    const double fv0 = (ta[0] * v0 + ta[1] * v1) + ta[2] * v2, fv1 = (te[0] * v0 + te[1] * v1) + te[2] * v2;
    t00[k] = wa[k] * (q0 * q0 + (fu0 * fu0 + fv0 * fv0) / 12.0);
    t01[k] = wa[k] * (q0 * q1 + (fu0 * fu1 + fv0 * fv1) / 12.0);
    t11[k] = wa[k] * (q1 * q1 + (fu1 * fu1 + fv1 * fv1) / 12.0);
  }
}

// Everything after the coverage looks within 2 px of the blob (coverage is 0 beyond the band): the
// box of the region's rows and columns that hold such pixels.
void BandBox(internal::CleanPass* pass) {
  const int w = pass->w, h = pass->h;
  int bx0 = w, by0 = h, bx1 = 0, by1 = 0;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = pass->coverage.outside.data() + static_cast<std::size_t>(y) * w;
    int first = 0, last = w - 1;
    while (first < w && row[first] > 2) ++first;
    if (first == w) continue;
    while (row[last] > 2) --last;
    bx0 = std::min(bx0, first), bx1 = std::max(bx1, last + 1), by0 = std::min(by0, y), by1 = y + 1;
  }
  pass->bx0 = bx0, pass->by0 = by0, pass->bx1 = bx1, pass->by1 = by1;
}

}  // namespace

// The coverage's moments over the pixels it covers. The sums in scalar locals, element by element as
// Eigen's (which would keep them in memory across the loop).
internal::CleanMoments internal::CoverageMoments(const internal::CoveredPixels& covered) {
  double omega = 0.0, area = 0.0, ray0 = 0.0, ray1 = 0.0, ray2 = 0.0, px0 = 0.0, px1 = 0.0;
  for (std::size_t k = 0; k < covered.size(); ++k) {
    const double a = covered.alpha[k], wa = covered.wa[k];
    omega += wa;
    ray0 += wa * static_cast<double>(covered.plane[0][k]), ray1 += wa * static_cast<double>(covered.plane[1][k]);
    ray2 += wa * static_cast<double>(covered.plane[2][k]);
    area += a;
    px0 += a * static_cast<double>(covered.u[k]), px1 += a * static_cast<double>(covered.v[k]);
  }
  internal::CleanMoments m;
  m.omega = omega, m.area = area;
  m.sum_px = Eigen::Vector2d(px0, px1);
  m.axis0 = Eigen::Vector3d(ray0, ray1, ray2).normalized();
  m.rho0 = std::acos(std::clamp(1.0 - omega / (2.0 * kPi), -1.0, 1.0));
  return m;
}

// Elongation: second moments of the coverage in the tangent plane at the mean ray (a disc: rho^2 / 4
// along every direction; a disc swept over L: L^2 / 12 more along the sweep, the same across it).
internal::CleanElongation internal::CoverageElongation(const internal::CoveredPixels& covered,
                                                       const Eigen::Vector3d& axis0, double omega,
                                                       internal::ElongationTerms* terms) {
  Eigen::Vector3d t_az, t_el;
  AzElTangents(axis0, &t_az, &t_el);
  covered.Elongation(axis0, t_az, t_el, terms);
  internal::CleanElongation e;
  double m00 = 0.0, m01 = 0.0, m11 = 0.0;
  double edge_omega2 = 0.0;  // sum of the edge pixels' squared solid angles: the seen area's noise
  for (std::size_t k = 0; k < covered.size(); ++k) {
    m00 += terms->t00[k], m01 += terms->t01[k], m11 += terms->t11[k];
    edge_omega2 += covered.omega2[k];  // + 0 off the band: the sum is never -0, so that changes nothing
  }
  Eigen::Matrix2d M;
  M << m00, m01, m01, m11;
  M /= omega;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  e.lmin = std::max(0.0, eig.eigenvalues()[0]), e.lmax = std::max(0.0, eig.eigenvalues()[1]);
  e.sweep = std::sqrt(12.0 * std::max(0.0, e.lmax - e.lmin));
  e.major_E = eig.eigenvectors()(0, 1) * t_az + eig.eigenvectors()(1, 1) * t_el;
  e.anisotropy = Eigen::Vector2d(M(0, 0) - M(1, 1), 2.0 * M(0, 1));
  e.edge_omega2 = edge_omega2;
  return e;
}

void internal::CoveredPixels::Elongation(const Eigen::Vector3d& axis, const Eigen::Vector3d& t_az,
                                         const Eigen::Vector3d& t_el, ElongationTerms* t) const {
  t->t00.resize(size()), t->t01.resize(size()), t->t11.resize(size());
  const float* planes[9];
  for (int c = 0; c < 9; ++c) planes[c] = plane[c].data();
  ElongationKernel(static_cast<int>(size()), axis.data(), t_az.data(), t_el.data(), planes, wa.data(), t->t00.data(),
                   t->t01.data(), t->t11.data());
}

void BallDetector::Impl::Measure(const ImageView<const std::uint8_t>& rgb, const Components& comps, const Blob& blob,
                                 const FrameInfo& frame, Detection* det) const {
  thread_local internal::CleanPass pass;
  MeasureRegion(rgb, comps, blob, frame, &pass);
  BandBox(&pass);
  CollectPixels(&pass);
  const internal::CleanMoments moments = internal::CoverageMoments(pass.covered);
  if (!SeenEnough(moments, det)) return;
  const internal::CleanElongation elongation =
      internal::CoverageElongation(pass.covered, moments.axis0, moments.omega, &pass.terms);

  const double pixel = camera_.PixelAngularSize(det->centre_px);
  const CapFitOptions fit_options = FitOptions(pixel);
  const std::optional<CapFit> fit = FitCap(pass.samples, moments.axis0, moments.rho0, fit_options);
  if (!fit) {
    det->reason = Reason::kTooSmall;
    return;
  }
  internal::CleanCap cap{*fit, Fractions(*fit, moments.omega, elongation.edge_omega2, pixel), false};
  const double occluded_below = std::min(o_.occluded_below, 1.0 - o_.occluded_sigmas * cap.seen.visible_sigma);
  // The eye's own rotation during the exposure (the efference copy): every direction streaks by it.
  const double eye_sweep = EyeSweep(frame, moments.axis0);
  const double smear_px = std::max(0.0, elongation.sweep - o_.smear_pixelisation_px * pixel) / (2.0 * fit->rho);
  const bool eye_smeared = eye_sweep / (2.0 * fit->rho) > o_.smear_above;
  // Not a whole disc (less seen than the fitted cap, or elongated), and the eye did not sweep:
  // something may hide part of the ball. A faded tail (the coverage grew beyond the band) is a
  // streak's, not an occluder's sharp edge.
  if (!eye_smeared && !pass.coverage.grown && cap.seen.inside > o_.border_inside_fraction &&
      (cap.seen.visible < occluded_below || smear_px > o_.occlusion_smear_share * o_.smear_above)) {
    RefitToLargestArc(moments, elongation.edge_omega2, fit_options, pixel, &pass, &cap);
  }

  det->smear = cap.occluded ? 0.0 : std::max(smear_px, eye_sweep / (2.0 * cap.fit.rho));
  det->axis_E = cap.fit.axis;
  det->rho_rad = cap.fit.rho;
  det->inside_fraction = cap.seen.inside;
  det->visible_fraction = cap.seen.visible;
  det->coverage_sigma = cap.fit.sigma;
  det->fit_unit_cov = cap.fit.unit_cov;
  det->pixel_rad = pixel;
  if (const auto uv = camera_.RayToPixel(cap.fit.axis)) det->centre_px = *uv;
  // A streak too short to call smeared still misleads the sharp cap: the fitted cap grows by about
  // L / pi (a disc swept by L adds 2 rho L to its area) or, where its faint tail is missed, shrinks,
  // and the centre follows the path. L: the eye's sweep (the efference copy) or, when the coverage
  // shows a tail (the ball's own motion, which nothing else tells), the streak the moments measure.
  const double streak = pass.coverage.grown ? std::max(elongation.sweep, eye_sweep) : eye_sweep;
  if (frame.exposure_s > 0) {
    const double sigma_alpha = std::max(o_.fit.prior_sigma, fit->sigma);
    SetStreak(moments.axis0, fit->rho, elongation.anisotropy,
              internal::CleanAnisotropySigma(pass.covered, moments.axis0, moments.omega, sigma_alpha), pixel, det);
    FitStreak(pass.swept_samples, cap.fit.axis, cap.fit.rho, elongation.anisotropy, pixel, det);
  }
  CleanVerdict(moments, elongation, cap, occluded_below, eye_sweep, frame, CleanCovariance(cap.fit, pixel, streak), det);
}

bool BallDetector::Impl::SeenEnough(const internal::CleanMoments& moments, Detection* det) const {
  det->area_px = moments.area;
  det->radius_px = std::sqrt(std::max(0.0, moments.area) / kPi);
  if (moments.area > 0) det->centre_px = moments.sum_px / moments.area;
  if (moments.area < o_.min_blob_px || !(moments.omega > 0.0)) {
    det->reason = Reason::kTooSmall;
    return false;
  }
  return true;
}

void BallDetector::Impl::MeasureRegion(const ImageView<const std::uint8_t>& rgb, const Components& comps,
                                       const Blob& blob, const FrameInfo& frame, internal::CleanPass* pass) const {
  // Region of interest: the blob with a margin for the edge band and the background ring, and for a
  // streak's tail (internal/edge_coverage.h: grown up to max_smear blob sizes), widened while the tail
  // reaches its edge.
  const Window& win = comps.window;
  const int blob_size = std::max(blob.x1 - blob.x0, blob.y1 - blob.y0);
  // Only a frame with an exposure has tails to look for (a still one keeps its sharp edges as before).
  const int max_growth = frame.exposure_s > 0 ? std::min(64, static_cast<int>(std::ceil(o_.max_smear * blob_size)) + 2) : 0;
  std::vector<std::uint8_t>& in_blob = pass->in_blob;
  std::vector<std::uint8_t>& other = pass->other;
  // The ring lies within 4 px of the blob; a tail is taken to go on when it comes within 5 px of the
  // region's edge, so a region that may grow one starts with the band 5 px inside it.
  for (int pad = max_growth > 0 ? 6 : 4;; pad *= 2) {
    const int x0 = std::max(win.x, blob.x0 - pad), y0 = std::max(win.y, blob.y0 - pad);
    const int x1 = std::min(win.x + win.width, blob.x1 + pad), y1 = std::min(win.y + win.height, blob.y1 + pad);
    const int w = x1 - x0, h = y1 - y0;
    pass->x0 = x0, pass->y0 = y0, pass->w = w, pass->h = h;
    in_blob.assign(static_cast<std::size_t>(w) * h, 0), other.assign(in_blob.size(), 0);
    const Window& lw = comps.labelled;  // the labels exist in this box only (0 beyond)
    const int lx0 = std::max(x0, lw.x), lx1 = std::min(x0 + w, lw.x + lw.width);
    const int label = blob.label;
    for (int y = std::max(y0, lw.y); y < std::min(y0 + h, lw.y + lw.height); ++y) {
      // Through restrict pointers, the bounds in locals: byte stores might alias anything, which
      // would keep the loop scalar.
      const int* __restrict row = comps.labels.ptr<int>(y - lw.y) + (lx0 - lw.x);
      std::uint8_t* __restrict b = in_blob.data() + static_cast<std::size_t>(y - y0) * w + (lx0 - x0);
      std::uint8_t* __restrict o = other.data() + static_cast<std::size_t>(y - y0) * w + (lx0 - x0);
      const int n = lx1 - lx0;
      for (int x = 0; x < n; ++x) {
        const int lab = row[x];
        b[x] = lab == label;
        o[x] = (lab != 0) & (lab != label);
      }
    }
    internal::MeasureCoverage(rgb, x0, y0, w, h, in_blob, other, chroma_, max_growth,
                              o_.streak_fit && frame.exposure_s > 0, &pass->coverage);
    const bool whole_window = x0 == win.x && y0 == win.y && w == win.width && h == win.height;
    if (!pass->coverage.reaches_region_edge || whole_window || pad > max_growth) break;
  }
}

void BallDetector::Impl::CollectPixels(internal::CleanPass* pass) const {
  const internal::EdgeCoverage& cov_px = pass->coverage;
  const int w = pass->w, x0 = pass->x0, y0 = pass->y0;
  const int bx0 = pass->bx0, by0 = pass->by0, bx1 = pass->bx1, by1 = pass->by1;
  // The outline's coverage bounds in the coverage's own precision.
  const float outline_min = static_cast<float>(o_.outline_coverage_min);
  const float outline_max = static_cast<float>(o_.outline_coverage_max);
  const std::size_t box_area = static_cast<std::size_t>(std::max(0, bx1 - bx0) * std::max(0, by1 - by0));
  pass->covered.Start(box_area);
  pass->samples.clear(), pass->outline.clear(), pass->inner.clear(), pass->swept_samples.clear();
  const bool swept = !cov_px.swept_alpha.empty();
  pass->samples.reserve(box_area);
  for (int y = by0; y < by1; ++y) {
    for (int x = bx0; x < bx1; ++x) {
      const int i = y * w + x;
      const float a = cov_px.alpha[i];
      const int out = cov_px.outside[i], in = cov_px.inside[i];
      if (a == 0.0f && out > 2) continue;  // neither covered nor near the edge: the box's corners
      const PixelGeometry& g = At(x0 + x, y0 + y);
      if (g.solid_angle == 0.0f) continue;
      const bool band = cov_px.band[i] != 0;
      if (a != 0.0f) pass->covered.Add(g, a, x0 + x, y0 + y, band);
      // The fit's pixels: within 2 px of the blob's edge on either side.
      if (out <= 2 && in <= 2) pass->samples.push_back({g.ray, g.d_du, g.d_dv, g.solid_angle, a, band, g.reach});
      if (swept && out <= 2) {
        pass->swept_samples.push_back({g.ray, g.d_du, g.d_dv, g.solid_angle, cov_px.swept_alpha[i], band || in >= 2, g.reach});
      }
      if (band && a > outline_min && a < outline_max) pass->outline.push_back({g.ray.cast<double>(), g.size});
      if (in == 2) pass->inner.push_back({g.ray.cast<double>(), g.size});
    }
  }
}

internal::SeenFractions BallDetector::Impl::Fractions(const CapFit& fit, double omega, double edge_omega2,
                                                       double pixel) const {
  // What a whole ball's seen coverage could miss by chance: the edge pixels' noise.
  const double cap = 2.0 * kPi * (1.0 - std::cos(fit.rho));
  const double in = CapInsideImage(fit.axis, fit.rho, pixel) ? cap : PredictedInImage(fit.axis, fit.rho);
  internal::SeenFractions s;
  s.inside = std::min(1.0, in / cap);
  s.visible = in > 0 ? omega / in : 0.0;
  s.visible_sigma = in > 0 ? fit.sigma * std::sqrt(edge_omega2) / in : 1.0;
  return s;
}

void BallDetector::Impl::RefitToLargestArc(const internal::CleanMoments& moments, double edge_omega2,
                                           const CapFitOptions& fit_options, double pixel, internal::CleanPass* pass,
                                           internal::CleanCap* cap) const {
  // The largest circular arc of the outline decides (a streak has none that holds all of it), and the
  // cap is fitted to the pixels along that arc alone. The arc's cap may not be over
  // arc_max_cap_factor / min_visible_fraction times the seen area.
  std::vector<internal::OutlineRay>& inner = pass->inner;
  const std::vector<internal::OutlineRay>& outline = pass->outline;
  if (inner.size() > static_cast<std::size_t>(o_.arc_subsample_above)) {
    std::vector<internal::OutlineRay> thin;
    for (std::size_t k = 0; k < inner.size(); k += inner.size() / static_cast<std::size_t>(o_.arc_subsample_to)) {
      thin.push_back(inner[k]);
    }
    inner.swap(thin);
  }
  const double rho_max = std::acos(std::max(
      -1.0, 1.0 - std::min(2.0, o_.arc_max_cap_factor / o_.min_visible_fraction * moments.omega / (2.0 * kPi))));
  const auto arc = internal::LargestArc(outline, inner, moments.axis0, moments.rho0, rho_max, o_.arc_tolerance_px);
  if (!arc || !(arc->fraction < o_.arc_whole_fraction)) return;
  std::vector<CoverageSample> on_arc;
  for (const CoverageSample& px : pass->samples) {
    // Near the arc's circle and nearest to an outline ray on it (not to the occluder's edge).
    const double d = std::atan2(arc->axis.cross(px.ray.cast<double>()).norm(), arc->axis.dot(px.ray.cast<double>()));
    if (std::abs(d - arc->rho) > o_.arc_band_px * px.reach) continue;
    const internal::OutlineRay* nearest = nullptr;
    double best = INFINITY;
    for (const auto& r : outline) {
      const double e = (r.ray - px.ray.cast<double>()).squaredNorm();
      if (e < best) best = e, nearest = &r;
    }
    if (nearest && internal::OnArc(*arc, *nearest, o_.arc_tolerance_px)) on_arc.push_back(px);
  }
  const auto refit = FitCap(on_arc, arc->axis, arc->rho, fit_options);
  if (!refit) return;
  const internal::SeenFractions seen = Fractions(*refit, moments.omega, edge_omega2, pixel);
  // The arc explains the blob as a hidden disc.
  if (seen.visible < cap->seen.visible - o_.arc_refit_margin && seen.inside > o_.border_inside_fraction) {
    cap->fit = *refit;
    cap->seen = seen;
    cap->occluded = true;
  }
}

Eigen::Matrix3d BallDetector::Impl::CleanCovariance(const CapFit& fit, double pixel, double streak) const {
  // The fit's, with the coverage noise in excess of the render noise (texture, a background edge
  // behind the ball: errors that run along the edge rather than pixel by pixel) counted over
  // edge_correlation_px pixels at a time, and floors for the edge's common-mode error.
  const double s0 = o_.fit.prior_sigma;
  const double noise = s0 * s0 + o_.edge_correlation_px * std::max(0.0, fit.sigma * fit.sigma - s0 * s0);
  Eigen::Matrix3d cov = noise * fit.unit_cov;
  cov += Eigen::Vector3d(std::pow(o_.direction_floor_px * pixel, 2), std::pow(o_.direction_floor_px * pixel, 2),
                         std::pow(o_.radius_floor_px * pixel, 2)).asDiagonal();
  cov *= o_.covariance_scale * o_.covariance_scale;
  // A sweep of L moves the sharp cap's size and centre (see Measure).
  cov(2, 2) += std::pow(o_.streak_rho_share * streak, 2);
  cov.topLeftCorner<2, 2>() += Eigen::Matrix2d::Identity() * std::pow(o_.streak_across_share * streak, 2);
  return cov;
}

void BallDetector::Impl::CleanVerdict(const internal::CleanMoments& moments, const internal::CleanElongation& elongation,
                                      const internal::CleanCap& cap, double occluded_below, double eye_sweep,
                                      const FrameInfo& frame, Eigen::Matrix3d cov, Detection* det) const {
  const bool smeared = det->smear > o_.smear_above;
  const double inside = cap.seen.inside, visible = cap.seen.visible;
  Eigen::Vector3d axis = cap.fit.axis;
  double rho = cap.fit.rho;
  double inflate = 1.0;
  if (inside < o_.border_inside_fraction) {
    det->reason = Reason::kAtBorder;
    if (inside < o_.min_inside_fraction) return;
    inflate = o_.degraded_inflation;
  } else if (cap.occluded || (visible < occluded_below && !smeared)) {
    det->reason = Reason::kOccluded;
    if (visible < o_.min_visible_fraction) return;
    // The less of the outline is seen, the less the choice of the arc can be trusted.
    inflate = o_.degraded_inflation / std::sqrt(visible);
  } else if (smeared) {
    det->reason = Reason::kSmeared;
    if (det->smear > o_.max_smear) return;
    // A streak: its centroid (the moments) is the ball at mid-exposure, and its width across the
    // sweep is the ball's (a swept disc keeps rho^2 / 4 across it). Neither the ball's speed nor its
    // path over the exposure is known: sigma = streak_along_share of the streak along it (without the
    // efference copy the measurement is also stamped at the frame's instant, half a streak away:
    // streak_along_unstamped), and smeared_rho_share of rho.
    axis = moments.axis0;
    rho = std::max(0.5 * moments.rho0, 2.0 * std::sqrt(elongation.lmin));
    const double length =
        std::max(elongation.sweep, eye_sweep) * (frame.X_WE_open ? o_.streak_along_share : o_.streak_along_unstamped);
    Eigen::Vector3d ta, te;
    AzElTangents(axis, &ta, &te);
    const Eigen::Vector2d u(elongation.major_E.dot(ta), elongation.major_E.dot(te));
    cov.topLeftCorner<2, 2>() += length * length * u * u.transpose() / std::max(1e-12, u.squaredNorm());
    cov(2, 2) += std::pow(o_.smeared_rho_share * rho, 2);
    inflate = o_.degraded_inflation;
  }
  cov *= inflate * inflate;
  // The streak comes from the same cut, hidden or smeared pixels: its sigmas grow as the centre's.
  if (det->streak) det->streak->cov *= inflate * inflate;
  SetMeasurement(axis, rho, cov, frame, det);
}

}  // namespace eyecatch::perception
