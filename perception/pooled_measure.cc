// The detector with a noisy sensor: evidence pooled over the ball's scale (see ball_detector.h).
//
// Finding the ball (LabelPooled): the window's linear image averaged over boxes of (2k + 1)^2 valid
// pixels, the clamping of the 8-bit image undone (SensorModel::Unclamp: a dim channel's read noise,
// clamped at 0, reads brighter and would shift the ball's chromaticity), then classified and labelled
// as a clean image is, the tolerance widened by two of the sigmas left, sigma_1 / (2k + 1) (sigma_1:
// one pixel's chromaticity noise, SensorModel::ChromaSigma). k starts where that is at most
// tolerance / pool_sigmas, is capped by the gate's predicted ball radius, and the search goes down to
// half of it (Detect): a box wider than the ball mixes the background's colour into it.
//
// Measuring it (MeasurePooled, PooledPixels): the pixels within k + 3 of the current cap's edge are the
// fit's and those k + 2 to k + 5 beyond it the background ring (in each pixel's own steps); each raw
// pixel, its clamping bias taken off (p' = p - (m - U(m)), m its box's mean), is unmixed into the
// ball's colour direction c (any brightness: shading varies over the ball) and the ring's mean colour G,
// weighted by its channels' noise W = Sigma^-1 (the sensor's variance at U(m)):
//   p' = a c + beta G,  alpha = 1 - beta,  Var[alpha] = [(A^T W A)^-1]_11,  A = [c G].
// G is the mean of the ring's sector (one of kSectors around the cap) the pixel lies in, where that
// sector's mean differs from the whole ring's beyond its noise (a ball against sky and wall: one mean
// would make the darker wall look like ball). All of them count as measured (CoverageSample::edge), so
// the cap fit pools their evidence; it starts from the angular radius that best explains them
// (ScanRadius: the pooled blob is wider than the ball), and the pixels and the ring follow the fit
// until it settles (a fragment of a large ball's pooled blob grows to it).
//
// The verdict (PooledVerdict: pooled_verdict.cc): the matched filter's SNR, the ball's colour and the
// covariance.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <Eigen/Eigenvalues>

#include "core/units.h"
#include "perception/cap_fit.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {
namespace {

constexpr int kSectors = 8;           // the background ring's sectors around the cap
constexpr int kSectorMinPixels = 4;    // fewer ring pixels in a sector: it takes the whole ring's mean
constexpr double kSectorChi2 = 30.0;   // chi-square, 3 dof, p < 1e-6

// The ring's colour sums and pixel counts by sector around the cap.
struct SectorSums {
  std::array<Eigen::Vector3d, kSectors> sum;
  std::array<int, kSectors> n{};
  SectorSums() { sum.fill(Eigen::Vector3d::Zero()); }
};

// Each fit pixel's background, out->bg: a sector keeps its own mean only where it differs from the whole
// ring's (out->G) beyond its noise (chi-square, 3 dof, p < 1e-6, under the sensor's variance there);
// else, and with too few pixels to tell, the whole ring's, whose noise is smaller.
void SectorBackgrounds(const SensorModel& sensor, const SectorSums& sums, internal::PooledPass* out) {
  std::array<Eigen::Vector3d, kSectors> G_sector;
  for (int i = 0; i < kSectors; ++i) {
    G_sector[i] = out->G;
    if (sums.n[i] < kSectorMinPixels) continue;
    const Eigen::Vector3d mean = sums.sum[i] / sums.n[i];
    double chi2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double var = sensor.Variance(mean[c]) / sums.n[i] + sensor.Variance(out->G[c]) / out->ring;
      chi2 += std::pow(mean[c] - out->G[c], 2) / std::max(1e-12, var);
    }
    if (chi2 > kSectorChi2) G_sector[i] = mean;
  }
  out->bg.resize(out->samples.size());
  for (std::size_t i = 0; i < out->samples.size(); ++i) out->bg[i] = G_sector[static_cast<std::size_t>(out->sector[i])];
}

// Each pixel unmixed into the ball's colour direction c (any brightness: shading varies over the ball)
// and its background G, weighted by its channels' noise W = Sigma^-1:
//   p' = a c + beta G,  [a, beta] = (A^T W A)^-1 A^T W p',  alpha = 1 - beta,
//   Var[alpha] = [(A^T W A)^-1]_11 ;
// false where a background has the ball's colour (the unmixing is singular).
bool UnmixPooled(const Eigen::Vector3d& c_ball, internal::PooledPass* out) {
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = c_ball;
  out->var_alpha.resize(out->samples.size());
  for (std::size_t i = 0; i < out->samples.size(); ++i) {
    A.col(1) = out->bg[i];
    const Eigen::Vector3d wdiag = out->var[i].cwiseMax(1e-9).cwiseInverse();
    const Eigen::Matrix2d N = A.transpose() * wdiag.asDiagonal() * A;
    if (!(std::abs(N.determinant()) > 1e-9 * N.trace() * N.trace())) return false;
    const Eigen::Matrix2d Ninv = N.inverse();
    const Eigen::Vector2d ab = Ninv * (A.transpose() * wdiag.cwiseProduct(out->colour[i]));
    out->samples[i].alpha = static_cast<float>(1.0 - ab[1]);
    out->var_alpha[i] = Ninv(1, 1);
  }
  return true;
}

}  // namespace

void BallDetector::Impl::PoolWindow(const ImageView<const std::uint8_t>& rgb, const Window& w, int k, cv::Mat* raw,
                                    cv::Mat* pooled) const {
  // The mean over the box of the valid pixels only: the foveated retina's corners see nothing (black),
  // which would darken every box that reaches them.
  thread_local cv::Mat valid, count;
  raw->create(w.height, w.width, CV_32FC3);
  valid.create(w.height, w.width, CV_32F);
  const auto& lin = chroma_.linear_table();
  for (int y = 0; y < w.height; ++y) {
    const std::uint8_t* row = rgb.row(w.y + y) + 3 * w.x;
    float* out = raw->ptr<float>(y);
    float* v = valid.ptr<float>(y);
    for (int x = 0; x < w.width; ++x) {
      v[x] = At(w.x + x, w.y + y).solid_angle > 0.0f ? 1.0f : 0.0f;
      for (int c = 0; c < 3; ++c) out[3 * x + c] = v[x] * lin[row[3 * x + c]];
    }
  }
  const cv::Size box(2 * k + 1, 2 * k + 1);
  cv::boxFilter(*raw, *pooled, -1, box, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(valid, count, -1, box, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  for (int y = 0; y < w.height; ++y) {
    float* p = pooled->ptr<float>(y);
    const float* n = count.ptr<float>(y);
    for (int x = 0; x < w.width; ++x) {
      for (int c = 0; c < 3; ++c) p[3 * x + c] = n[x] > 0.0f ? p[3 * x + c] / n[x] : 0.0f;
    }
  }
}

int BallDetector::Impl::PoolingRadius(const std::optional<Gate>& gate) const {
  if (pool_k_ == 0) return 0;
  int k = pool_k_;
  // The pooled ball keeps a core of its own colour: the box no wider than the ball.
  if (gate && gate->radius_px > 0) k = std::min(k, std::max(1, static_cast<int>(0.7 * gate->radius_px)));
  return k;
}

internal::Components BallDetector::Impl::LabelPooled(const ImageView<const std::uint8_t>& rgb, const Window& w,
                                                     int k) const {
  if (w.area() == 0) return Label(rgb, w, pooled_chroma_[static_cast<std::size_t>(k - 1)]);
  thread_local cv::Mat linear, smooth;
  thread_local std::vector<std::uint8_t> pooled;
  PoolWindow(rgb, w, k, &linear, &smooth);
  // Back to sRGB bytes (of the colour the pooled mean says, clamping undone) in an image of the frame's
  // size (only the window is written or read).
  pooled.resize(static_cast<std::size_t>(W_) * H_ * 3);
  const auto& table = pooled_to_srgb_;
  for (int y = 0; y < w.height; ++y) {
    const float* in = smooth.ptr<float>(y);
    std::uint8_t* out = pooled.data() + (static_cast<std::size_t>(w.y + y) * W_ + w.x) * 3;
    for (int i = 0; i < 3 * w.width; ++i) {
      out[i] = table[static_cast<std::size_t>(std::lround(std::clamp(in[i], 0.0f, 1.0f) * 4096.0f))];
    }
  }
  const ImageView<const std::uint8_t> view(pooled.data(), W_, H_, 3, static_cast<std::ptrdiff_t>(W_) * 3);
  return Label(view, w, pooled_chroma_[static_cast<std::size_t>(k - 1)]);
}

bool BallDetector::Impl::PooledPixels(const ImageView<const std::uint8_t>& rgb, const Eigen::Vector3d& axis, double rho,
                                      int k, internal::PooledPass* out) const {
  // The box that holds the cap with its margins: its radius over the smaller of the pixel's steps
  // there (the foveated warp stretches a pixel radially), plus the ring and the pooling.
  const auto centre = camera_.RayToPixel(axis);
  if (!centre || !camera_.IsValidPixel(*centre)) return false;
  const PixelGeometry& gc = At(static_cast<int>(std::lround(std::clamp(centre->x(), 0.0, W_ - 1.0))),
                               static_cast<int>(std::lround(std::clamp(centre->y(), 0.0, H_ - 1.0))));
  const double step = std::max(1e-9, static_cast<double>(std::min(gc.d_du.norm(), gc.d_dv.norm())));
  const double extent = 1.5 * rho / step + k + 7;
  const int x0 = std::max(0, static_cast<int>(std::floor(centre->x() - extent)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre->y() - extent)));
  const int x1 = std::min(W_, static_cast<int>(std::ceil(centre->x() + extent)) + 1);
  const int y1 = std::min(H_, static_cast<int>(std::ceil(centre->y() + extent)) + 1);
  const int w = x1 - x0, h = y1 - y0;
  if (w <= 0 || h <= 0) return false;
  // Raw linear colours, each with its clamping bias taken off: p' = p - (m - U(m)), m the pooled
  // (box-filtered) value there and U(m) = SensorModel::Unclamp(m) the colour that pooled value says, so
  // E[p'] is the pixel's true mean also where read noise was clamped at black.
  thread_local cv::Mat raw, pooled;
  PoolWindow(rgb, {x0, y0, w, h}, k, &raw, &pooled);
  const Eigen::Vector3f a = axis.cast<float>();
  Eigen::Vector3d t1, t2;
  AzElTangents(axis, &t1, &t2);
  const Eigen::Vector3f t1f = t1.cast<float>(), t2f = t2.cast<float>();
  *out = internal::PooledPass{};
  out->box_pixels = (2 * k + 1) * (2 * k + 1);
  Eigen::Vector3d G = Eigen::Vector3d::Zero();
  SectorSums ring;
  for (int y = 0; y < h; ++y) {
    const float* r = raw.ptr<float>(y);
    const float* m = pooled.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const PixelGeometry& g = At(x0 + x, y0 + y);
      if (g.solid_angle == 0.0f) continue;
      // How far outside the cap's edge, in the pixel's own steps.
      const double phi = std::acos(std::clamp(static_cast<double>(a.dot(g.ray)), -1.0, 1.0));
      const double beyond = (phi - rho) / g.size;
      const bool fit = beyond <= k + 3, in_ring = beyond >= k + 2 && beyond <= k + 5;
      if (!fit && !in_ring) continue;
      Eigen::Vector3d p, var, box;
      for (int c = 0; c < 3; ++c) {
        const double mc = m[3 * x + c];
        const double u = unclamp_[static_cast<std::size_t>(std::lround(std::clamp(mc, 0.0, 1.0) * 4096.0))];
        p[c] = r[3 * x + c] - mc + u;
        var[c] = o_.sensor.Variance(u);
        box[c] = u;
      }
      const double around = std::atan2(static_cast<double>(t2f.dot(g.ray)), static_cast<double>(t1f.dot(g.ray)));
      const int sec = std::clamp(static_cast<int>((around + kPi) / (2.0 * kPi) * kSectors), 0, kSectors - 1);
      if (in_ring) G += p, ++out->ring, ring.sum[sec] += p, ++ring.n[sec];
      if (fit) {
        out->sector.push_back(sec);
        out->samples.push_back({g.ray, g.d_du, g.d_dv, g.solid_angle, 0.0f, true, g.reach});
        out->colour.push_back(p);
        out->box.push_back(box);
        out->var.push_back(var);
      }
    }
  }
  if (out->ring < 8 || out->samples.size() < 8) return false;
  out->G = G / out->ring;
  SectorBackgrounds(o_.sensor, ring, out);
  return UnmixPooled(c_ball_.cast<double>(), out);
}

namespace {

// The pooled blob is the ball widened by the box filter (and by noise that passes the widened
// tolerance), and the cap's coverage has no slope a pixel away from its edge, so a fit started from
// the blob's size cannot shrink to the ball. The angular radius that best explains the unmixed
// coverages with the axis held (least squares over a geometric scan from a fifth of the blob's to
// beyond it) starts the fit instead: a matched filter over the ball's scale.
double ScanRadius(const std::vector<CoverageSample>& samples, const Eigen::Vector3d& axis, double rho) {
  double best = rho, best_cost = INFINITY;
  for (double f = 0.2; f < 1.25; f *= 1.08) {
    double cost = 0.0;
    for (const CoverageSample& px : samples) {
      const double r = px.alpha - CapCoverage(px, axis, f * rho);
      cost += r * r;
    }
    if (cost < best_cost) best_cost = cost, best = f * rho;
  }
  return best;
}

// The jackknife over the ring's sectors: the cap refitted without each sector's pixels in turn,
//   J = (n - 1) / n sum_s (theta_s - mean)(theta_s - mean)^T,  theta = (t_az, t_el, rho),
// which sees what the fit's own covariance cannot: errors shared along a stretch of the edge.
Eigen::Matrix3d SectorJackknife(const internal::PooledPass& pass, const CapFit& fit, const CapFitOptions& options) {
  Eigen::Vector3d t_az, t_el;
  AzElTangents(fit.axis, &t_az, &t_el);
  thread_local std::vector<CoverageSample> rest;
  std::vector<Eigen::Vector3d> theta;
  for (int s = 0; s < kSectors; ++s) {
    rest.clear();
    for (std::size_t i = 0; i < pass.samples.size(); ++i) {
      if (pass.sector[i] != s) rest.push_back(pass.samples[i]);
    }
    if (rest.size() == pass.samples.size() || rest.size() < 8) continue;
    const std::optional<CapFit> f = FitCap(rest, fit.axis, fit.rho, options);
    if (f) theta.emplace_back(t_az.dot(f->axis), t_el.dot(f->axis), f->rho - fit.rho);
  }
  const double n = static_cast<double>(theta.size());
  if (n < 3) return Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& t : theta) mean += t / n;
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (const auto& t : theta) J += (t - mean) * (t - mean).transpose();
  return (n - 1.0) / n * J;
}

}  // namespace

void BallDetector::Impl::MeasurePooled(const ImageView<const std::uint8_t>& rgb, const Components& comps,
                                       const Blob& blob, const FrameInfo& frame, int k, Detection* det) const {
  // The first cap from the pooled blob: its mean ray and its solid angle.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double omega = 0.0;
  const Window& lw = comps.labelled;
  for (int y = blob.y0; y < blob.y1; ++y) {
    const int* row = comps.labels.ptr<int>(y - lw.y);
    for (int x = blob.x0; x < blob.x1; ++x) {
      if (row[x - lw.x] != blob.label) continue;
      const PixelGeometry& g = At(x, y);
      axis += g.solid_angle * g.ray.cast<double>();
      omega += g.solid_angle;
    }
  }
  if (!(omega > 0)) {
    det->reason = Reason::kTooSmall;
    return;
  }
  axis.normalize();
  double rho = std::acos(std::clamp(1.0 - omega / (2.0 * kPi), -1.0, 1.0));
  const double pixel = camera_.PixelAngularSize(blob.centroid);
  const internal::PooledStreak streak = frame.exposure_s > 0 ? BlobStreak(comps, blob, axis, k) : internal::PooledStreak{};
  CapFitOptions fit_options = FitOptions(pixel);
  // The pixels follow the cap: a fragment of a large ball's pooled blob grows to the whole ball.
  thread_local internal::PooledPass pass;
  std::optional<CapFit> fit;
  double pred_var = 0.0;
  for (int it = 0; it < 3; ++it) {
    if (!PooledPixels(rgb, axis, rho, k, &pass)) {
      det->reason = Reason::kLowSnr;  // too little around it, or a background of the ball's colour
      return;
    }
    double var_sum = 0.0;
    for (const double v : pass.var_alpha) var_sum += v;
    pred_var = var_sum / static_cast<double>(pass.var_alpha.size());
    if (it == 0) rho = ScanRadius(pass.samples, axis, rho);
    fit_options.prior_sigma = std::sqrt(pred_var + o_.fit.prior_sigma * o_.fit.prior_sigma);
    fit = FitCap(pass.samples, axis, rho, fit_options);
    if (!fit) {
      det->reason = Reason::kTooSmall;
      return;
    }
    const double moved = std::atan2(axis.cross(fit->axis).norm(), axis.dot(fit->axis)) + std::abs(fit->rho - rho);
    axis = fit->axis, rho = fit->rho;
    if (moved < 0.3 * pixel) break;
  }
  internal::PooledStreak seen = streak;
  if (frame.exposure_s > 0) {
    const internal::PooledStreak c = internal::CoverageStreak(pass, *fit);
    if (c.length > seen.length) seen = c;
    SetStreak(fit->axis, fit->rho, c.anisotropy, c.anisotropy_sigma, pixel, det);
    FitStreak(pass.samples, fit->axis, fit->rho, c.anisotropy, pixel, det);
  }
  // (6) The occlusion check, on a cap with image all around its ring and no sweep to explain its shape.
  internal::PooledCap cap{*fit, 1.0, false};
  const double sweep = std::max(EyeSweep(frame, fit->axis), seen.length);
  if (sweep < o_.occlusion_smear_share * o_.smear_above * 2.0 * fit->rho &&
      CapInsideImage(fit->axis, fit->rho + (k + 4) * pixel, pixel)) {
    cap = PooledOcclusion(*fit, fit_options, pixel, &pass);
  }
  det->visible_fraction = cap.visible;
  if (cap.occluded) det->reason = Reason::kOccluded;
  PooledVerdict(pass, cap.fit, pred_var, SectorJackknife(pass, cap.fit, fit_options), frame, k, seen, det);
}

}  // namespace eyecatch::perception
