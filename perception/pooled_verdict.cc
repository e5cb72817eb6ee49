// The verdict on a pooled measurement (PooledVerdict; pooled_measure.cc measures): the matched
// filter's signal to noise of the fitted cap,
//   SNR = sum_i alpha_hat_i / sqrt(sum_i alpha_hat_i^2 Var[alpha_i]) ,
// below min_snr: low_snr; the cap's colour (its least-squares amplitude B = sum a (p' - (1 - a) g) /
// sum a^2, a the still cap's coverage or, when the pooled blob or the coverages show a streak and it
// explains the pixels better, the cap's swept along it: swept_cap_fit.h) must differ from the
// background's chromaticity by 3 of its sigmas (else low_snr) and lie within the tolerance and those
// sigmas of the nominal ball's (else no_blob). The covariance is the fit's residual noise, counted
// once where the sensor explains it and over edge_correlation_px pixels beyond, plus the jackknife
// over the ring's sectors (SectorJackknife: errors shared along a stretch of the edge), with floors in
// local pixels and in a share of rho, all grown by 1 + (low_snr_inflation / SNR)^2 (the linearised
// fit's shortfall near the threshold), and a sweep's
// (the eye's, or the ball's own: the pooled blob's elongation, BlobStreak, or the coverages' moments,
// CoverageStreak, both in pooled_streak.cc) inflation as the clean path's. Before the verdict, the
// occlusion check (PooledOcclusion, pooled_occlusion.cc) reads the outline wedge by wedge and refits
// the cap to the visible ones when a stretch is hidden: occluded, the sigmas inflated by
// degraded_inflation / sqrt(seen share) as on a clean image, none below min_visible_fraction.

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "perception/cap_fit.h"
#include "perception/swept_cap_fit.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

namespace {

// The ball's colour as the least-squares amplitude of a coverage model over the fitted pixels,
//   B = sum a_i (p_i - (1 - a_i) g_i) / sum a_i^2 ,  Var[B] = sum a_i^2 Var[p_i] / (sum a_i^2)^2 ,
// and how well the model explains them: chi2 = sum_i |p_i - a_i B - (1 - a_i) g_i|^2 / Var[p_i].
struct CapColour {
  Eigen::Vector3d B = Eigen::Vector3d::Zero(), B_var = Eigen::Vector3d::Zero();
  double chi2 = INFINITY;
};

CapColour FitColour(const internal::PooledPass& pass, const std::vector<double>& coverage) {
  CapColour out;
  double s2 = 0.0;
  Eigen::Vector3d num = Eigen::Vector3d::Zero(), num_var = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    const double a = coverage[i];
    s2 += a * a;
    num += a * (pass.colour[i] - (1.0 - a) * pass.bg[i]);
    num_var += a * a * pass.var[i];
  }
  if (!(s2 > 0)) return out;
  out.B = num / s2, out.B_var = num_var / (s2 * s2);
  out.chi2 = 0.0;
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    const Eigen::Vector3d r = pass.colour[i] - coverage[i] * out.B - (1.0 - coverage[i]) * pass.bg[i];
    out.chi2 += r.cwiseAbs2().cwiseQuotient(pass.var[i].cwiseMax(1e-12)).sum();
  }
  return out;
}

// The matched filter's signal to noise of the fitted cap, the seen coverage, and the ball's colour
// (FitColour) from the still cap's coverage or, with a streak (`positions` > 0), the swept cap's where
// that explains the pixels better: a streak spreads the ball thinner over more pixels than the still
// cap covers, whose amplitude would mix the background into the colour, while a streak found where
// there is none (a ball on a wall's top, whose edge the coverages follow) would subtract background
// the ball never showed.
struct CapSignal {
  double snr = 0.0, area = 0.0;
  CapColour colour;
};

CapSignal MeasureSignal(const internal::PooledPass& pass, const CapFit& fit, const Eigen::Vector2d& sweep_azel, int positions) {
  thread_local std::vector<double> still, swept;
  still.resize(pass.samples.size());
  swept.clear();
  CapSignal out;
  double signal = 0.0, noise2 = 0.0;
  for (std::size_t i = 0; i < pass.samples.size(); ++i) {
    const double ah = CapCoverage(pass.samples[i], fit.axis, fit.rho);
    still[i] = ah;
    if (positions > 0) swept.push_back(SweptCapCoverage(pass.samples[i], fit.axis, fit.rho, sweep_azel, positions));
    signal += ah;
    noise2 += ah * ah * pass.var_alpha[i];
    out.area += pass.samples[i].alpha;
  }
  out.snr = noise2 > 0 ? signal / std::sqrt(noise2) : 0.0;
  out.colour = FitColour(pass, still);
  if (positions > 0) {
    const CapColour c = FitColour(pass, swept);
    if (c.chi2 < out.colour.chi2) out.colour = c;
  }
  return out;
}

// The ball's colour must show: a patch merely darker or brighter than its surround also unmixes to
// some coverage (a dark one as a ball of no brightness). Its chromaticity must differ from the
// background's (G) by more than 3 sigma of its own noise, else its colour cannot be told (low_snr),
// and lie within the tolerance and those 3 sigma of the nominal (q_ball), else it is something else (a
// brick, the skin: no_blob).
Reason ColourReason(const CapColour& colour, const Eigen::Vector3d& G, const Eigen::Vector3d& q_ball, double tolerance) {
  const Eigen::Vector3d &B = colour.B, &B_var = colour.B_var;
  if (!std::isfinite(colour.chi2) || !(B.sum() > 0)) return Reason::kLowSnr;
  const Eigen::Vector3d q = B / B.sum();
  double v = 0.0;
  for (int c = 0; c < 3; ++c) v += B_var[c] * (1.0 - 2.0 * q[c] + q.squaredNorm());
  const double chroma_3sigma = 3.0 * std::sqrt(v) / B.sum();
  if ((q - G / G.sum()).norm() <= chroma_3sigma) return Reason::kLowSnr;
  if ((q - q_ball).norm() > tolerance + chroma_3sigma) return Reason::kNoBlob;
  return Reason::kNone;
}

// The still cap's covariance: the residual noise, once where the sensor explains it and correlated
// beyond, the jackknife, floors in local pixels (the clean image's and the pooled model's own: a
// constant background around the ball, the clamping undone from pooled values at its edge, the
// shading of a large ball's unlit side: errors no residual shows) and a share of the ball's radius
// (they grow with it), all grown near the SNR threshold (snr_inflation).
Eigen::Matrix3d StillCovariance(const DetectorOptions& o, const CapFit& fit, double pred_var, const Eigen::Matrix3d& jackknife,
                                double pixel, double snr_inflation) {
  const double f2 = fit.sigma * fit.sigma, s0 = o.fit.prior_sigma;
  const double noise = f2 + (o.edge_correlation_px - 1.0) * std::max(0.0, f2 - pred_var - s0 * s0);
  Eigen::Matrix3d cov = noise * fit.unit_cov + jackknife;
  const double floor_rel = o.pooled_floor_rel * fit.rho;
  const double floor_dir = std::hypot(std::hypot(o.direction_floor_px, o.pooled_floor_px) * pixel, floor_rel);
  const double floor_rho = std::hypot(std::hypot(o.radius_floor_px, o.pooled_floor_px) * pixel, floor_rel);
  cov += Eigen::Vector3d(floor_dir * floor_dir, floor_dir * floor_dir, floor_rho * floor_rho).asDiagonal();
  return cov * (o.covariance_scale * o.covariance_scale * snr_inflation);
}

}  // namespace

void BallDetector::Impl::PooledVerdict(const internal::PooledPass& pass, const CapFit& fit, double pred_var,
                                       const Eigen::Matrix3d& jackknife, const FrameInfo& frame, int k,
                                       const internal::PooledStreak& streak, Detection* det) const {
  const double pixel = camera_.PixelAngularSize(det->centre_px);
  const int positions = streak.length > 0.0 ? std::clamp(static_cast<int>(std::ceil(streak.length / (o_.streak_spacing_px * pixel))) + 1,
                                                         2, o_.streak_max_positions)
                                            : 0;
  const CapSignal signal = MeasureSignal(pass, fit, streak.length * streak.major, positions);
  det->area_px = signal.area;
  det->radius_px = std::sqrt(std::max(0.0, signal.area) / kPi);
  det->axis_E = fit.axis;
  det->rho_rad = fit.rho;
  det->coverage_sigma = fit.sigma;
  det->fit_unit_cov = fit.unit_cov;
  if (const auto uv = camera_.RayToPixel(fit.axis)) det->centre_px = *uv;
  det->pixel_rad = camera_.PixelAngularSize(det->centre_px);
  det->snr = signal.snr;
  if (!std::isfinite(signal.colour.chi2) || signal.snr < o_.min_snr) {
    det->reason = Reason::kLowSnr;
    return;
  }
  if (const Reason r = ColourReason(signal.colour, pass.G, o_.ball_color / o_.ball_color.sum(), tolerance_); r != Reason::kNone) {
    det->reason = r;
    return;
  }
  const double cap = 2.0 * kPi * (1.0 - std::cos(fit.rho));
  det->inside_fraction = CapInsideImage(fit.axis, fit.rho, pixel) ? 1.0 : std::min(1.0, PredictedInImage(fit.axis, fit.rho) / cap);
  // The ring and the pooling reach k + 5 pixels past the edge: they must find the image there too
  // (else the cap counts as cut, reported as 0.99 inside).
  const bool ring_cut =
      det->inside_fraction >= o_.border_inside_fraction && !CapInsideImage(fit.axis, fit.rho + (k + 4) * pixel, pixel);
  if (ring_cut) det->inside_fraction = 0.99;
  const double snr_inflation = 1.0 + std::pow(o_.low_snr_inflation / signal.snr, 2);
  Eigen::Matrix3d cov = StillCovariance(o_, fit, pred_var, jackknife, pixel, snr_inflation);
  // A sweep over the exposure smears the disc along it: the eye's (the efference copy tells how far)
  // or the ball's own (the pooled blob's elongation). The disc fitted to a streak sits near its middle
  // and grows with it: as the clean path's, streak_rho_share of it on rho, streak_across_share across,
  // and streak_along_share along it (every way when the streak's direction is unknown).
  const double sweep = std::max(EyeSweep(frame, fit.axis), streak.length);
  det->smear = sweep / (2.0 * fit.rho);
  cov(2, 2) += std::pow(o_.streak_rho_share * sweep, 2);
  cov.topLeftCorner<2, 2>() += Eigen::Matrix2d::Identity() * std::pow(o_.streak_across_share * sweep, 2);
  cov.topLeftCorner<2, 2>() += std::pow(o_.streak_along_share * sweep, 2) * streak.major * streak.major.transpose();
  if (streak.length == 0.0) {
    cov.topLeftCorner<2, 2>() += Eigen::Matrix2d::Identity() * std::pow(o_.streak_along_share * sweep, 2);
  }
  double inflate = 1.0;
  if (det->inside_fraction < o_.border_inside_fraction || ring_cut) {
    // The pooling and the ring reach past the border, where the model of neither holds.
    det->reason = Reason::kAtBorder;
    return;
  } else if (det->reason == Reason::kOccluded) {
    if (det->visible_fraction < o_.min_visible_fraction) return;
    inflate = o_.degraded_inflation / std::sqrt(det->visible_fraction);  // as on a clean image
  } else if (det->smear > o_.smear_above) {
    det->reason = Reason::kSmeared;
    if (det->smear > o_.max_smear) return;
    inflate = o_.degraded_inflation;
  }
  cov *= inflate * inflate;
  // The streak is fitted to the same noisy coverages near the same threshold: its sigmas grow as the
  // centre's.
  if (det->streak) det->streak->cov *= snr_inflation * inflate * inflate;
  SetMeasurement(fit.axis, fit.rho, cov, frame, det);
}
}  // namespace eyecatch::perception
