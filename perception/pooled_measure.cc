// The detector with a noisy sensor: evidence pooled over the ball's scale (see ball_detector.h).
//
// Finding the ball: the window's linear image box-filtered over (2k + 1)^2 pixels, the clamping of the
// 8-bit image undone (SensorModel::Unclamp: a dim channel's noise, clamped at 0, reads brighter and
// would shift the ball's chromaticity), where one pixel's
// chromaticity noise sigma_1 (perception/sensor_model.h) falls to sigma_1 / (2k + 1) <= tolerance /
// pool_sigmas, then classified and labelled as a clean image is (the tolerance widened by two of those
// sigmas). k is capped by the gate's predicted ball radius, so pooling never mixes the ball away.
//
// Measuring it: over the pooled blob grown by k + 3 pixels, every raw pixel p_i is unmixed into the
// ball's colour direction c (any brightness: shading varies over the ball) and the background's mean
// colour G (a ring k + 2 to k + 4 pixels out),
//   p_i = a_i c + beta_i G (least squares),  alpha_i = 1 - beta_i = 1 - m . p_i,
//   Var[alpha_i] = m^T Sigma_i m,
// Sigma_i the sensor's variance at the pixel's modelled colour alpha_hat_i B + (1 - alpha_hat_i) G (B
// the blob's mean colour). All these pixels are measured (CoverageSample::edge), so the fit pools their
// evidence; its pooled residual noise is the covariance's, counted once where it is the sensor's
// (white) and over edge_correlation_px pixels where it exceeds it (texture, which runs along the edge).
//
// Signal to noise: the matched filter of the fitted cap against the background,
//   SNR = sum_i alpha_hat_i / sqrt(sum_i alpha_hat_i^2 Var[alpha_i]) ;
// below min_snr the ball cannot be told from noise: low_snr, no measurement.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/units.h"
#include "perception/cap_fit.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {
namespace {

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

}  // namespace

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
  linear.create(w.height, w.width, CV_32FC3);
  const auto& lin = chroma_.linear_table();
  for (int y = 0; y < w.height; ++y) {
    const std::uint8_t* row = rgb.row(w.y + y) + 3 * w.x;
    float* out = linear.ptr<float>(y);
    for (int i = 0; i < 3 * w.width; ++i) out[i] = lin[row[i]];
  }
  cv::boxFilter(linear, smooth, -1, cv::Size(2 * k + 1, 2 * k + 1), cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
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

void BallDetector::Impl::MeasurePooled(const ImageView<const std::uint8_t>& rgb, const Components& comps,
                                       const Blob& blob, const FrameInfo& frame, int k, Detection* det) const {
  // The region: the blob's box grown by the ring's outer radius, within the image.
  const int pad = k + 5;
  const int x0 = std::max(0, blob.x0 - pad), y0 = std::max(0, blob.y0 - pad);
  const int x1 = std::min(W_, blob.x1 + pad), y1 = std::min(H_, blob.y1 + pad);
  const int w = x1 - x0, h = y1 - y0;
  cv::Mat not_blob(h, w, CV_8U, cv::Scalar(255)), not_other(h, w, CV_8U, cv::Scalar(255));
  const Window& lw = comps.labelled;
  for (int y = std::max(y0, lw.y); y < std::min(y1, lw.y + lw.height); ++y) {
    const int* row = comps.labels.ptr<int>(y - lw.y);
    for (int x = std::max(x0, lw.x); x < std::min(x1, lw.x + lw.width); ++x) {
      const int lab = row[x - lw.x];
      if (lab == blob.label) not_blob.at<std::uint8_t>(y - y0, x - x0) = 0;
      if (lab != 0 && lab != blob.label) not_other.at<std::uint8_t>(y - y0, x - x0) = 0;
    }
  }
  // Chessboard distances (exact for DIST_C) from the blob, into it, and from the other blobs.
  cv::Mat d_out, d_in, d_other;
  cv::distanceTransform(not_blob, d_out, cv::DIST_C, 3, CV_32F);
  cv::Mat is_blob = 255 - not_blob;
  cv::distanceTransform(is_blob, d_in, cv::DIST_C, 3, CV_32F);
  cv::distanceTransform(not_other, d_other, cv::DIST_C, 3, CV_32F);

  // Raw linear colours, each with its clamping bias taken off: p' = p - (m - U(m)), m the region's
  // pooled (box-filtered) value there and U(m) = SensorModel::Unclamp(m) the colour that pooled value
  // says, so E[p'] is the pixel's true mean also where read noise was clamped at black.
  const auto& lin = chroma_.linear_table();
  thread_local cv::Mat raw, pooled;
  raw.create(h, w, CV_32FC3);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = rgb.row(y0 + y) + 3 * x0;
    float* out = raw.ptr<float>(y);
    for (int i = 0; i < 3 * w; ++i) out[i] = lin[row[i]];
  }
  cv::boxFilter(raw, pooled, -1, cv::Size(2 * k + 1, 2 * k + 1), cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  struct Px {
    int x, y;
    Eigen::Vector3d p;    // debiased colour
    Eigen::Vector3d var;  // its variance per channel, at the pooled colour
  };
  std::vector<Px> fit_px;
  Eigen::Vector3d G = Eigen::Vector3d::Zero();
  int ring = 0;
  for (int y = 0; y < h; ++y) {
    const float* r = raw.ptr<float>(y);
    const float* m = pooled.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const PixelGeometry& g = At(x0 + x, y0 + y);
      const float dout = d_out.at<float>(y, x), dother = d_other.at<float>(y, x);
      if (g.solid_angle == 0.0f || dother <= k + 1) continue;
      Px q{x0 + x, y0 + y, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      for (int c = 0; c < 3; ++c) {
        const double mc = m[3 * x + c];
        const double u = unclamp_[static_cast<std::size_t>(std::lround(std::clamp(mc, 0.0, 1.0) * 4096.0))];
        q.p[c] = r[3 * x + c] - mc + u;
        q.var[c] = o_.sensor.Variance(u);
      }
      if (dout <= k + 3) fit_px.push_back(q);
      if (dout >= k + 2 && dout <= k + 4) G += q.p, ++ring;
    }
  }
  if (ring < 8 || fit_px.size() < 8) {
    det->reason = Reason::kTooSmall;
    return;
  }
  G /= ring;
  // Each pixel unmixed into the ball's colour direction c (any brightness: shading varies over the
  // ball) and the background G, weighted by its channels' noise W = Sigma^-1:
  //   p' = a c + beta G,  [a, beta] = (A^T W A)^-1 A^T W p',  alpha = 1 - beta,
  //   Var[alpha] = [(A^T W A)^-1]_11 .
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = c_ball_.cast<double>();
  A.col(1) = G;
  std::vector<CoverageSample> samples(fit_px.size());
  std::vector<double> var_alpha(fit_px.size());
  Eigen::Vector3d axis0 = Eigen::Vector3d::Zero();
  double omega = 0.0, var_sum = 0.0;
  for (std::size_t i = 0; i < fit_px.size(); ++i) {
    const PixelGeometry& g = At(fit_px[i].x, fit_px[i].y);
    const Eigen::Vector3d wdiag = fit_px[i].var.cwiseMax(1e-9).cwiseInverse();
    const Eigen::Matrix2d N = A.transpose() * wdiag.asDiagonal() * A;
    const Eigen::Matrix2d Ninv = N.inverse();
    const Eigen::Vector2d ab = Ninv * (A.transpose() * wdiag.cwiseProduct(fit_px[i].p));
    const double alpha = 1.0 - ab[1];
    var_alpha[i] = Ninv(1, 1);
    samples[i] = {g.ray, g.d_du, g.d_dv, g.solid_angle, static_cast<float>(alpha), true, g.reach};
    omega += alpha * g.solid_angle;
    var_sum += var_alpha[i];
    if (d_out.at<float>(fit_px[i].y - y0, fit_px[i].x - x0) == 0) axis0 += g.solid_angle * g.ray.cast<double>();
  }
  const double pixel = camera_.PixelAngularSize(blob.centroid);
  const double pred_var = var_sum / static_cast<double>(fit_px.size());
  CapFitOptions fit_options = o_.fit;
  fit_options.tolerance_rad = 0.005 * pixel;
  fit_options.prior_sigma = std::sqrt(pred_var + o_.fit.prior_sigma * o_.fit.prior_sigma);
  const double rho0 = std::acos(std::clamp(1.0 - std::max(omega, 0.25 * pixel * pixel) / (2.0 * kPi), -1.0, 1.0));
  const std::optional<CapFit> fit = FitCap(samples, axis0.normalized(), rho0, fit_options);
  if (!fit) {
    det->reason = Reason::kTooSmall;
    return;
  }
  // The matched filter's signal to noise.
  double signal = 0.0, noise2 = 0.0, area = 0.0;
  for (std::size_t i = 0; i < fit_px.size(); ++i) {
    const double ah = CapCoverage(samples[i], fit->axis, fit->rho);
    signal += ah;
    noise2 += ah * ah * var_alpha[i];
    area += samples[i].alpha;
  }
  const double snr = noise2 > 0 ? signal / std::sqrt(noise2) : 0.0;
  det->area_px = area;
  det->radius_px = std::sqrt(std::max(0.0, area) / kPi);
  det->axis_E = fit->axis;
  det->rho_rad = fit->rho;
  det->coverage_sigma = fit->sigma;
  det->fit_unit_cov = fit->unit_cov;
  det->pixel_rad = pixel;
  det->visible_fraction = 1.0;
  if (const auto uv = camera_.RayToPixel(fit->axis)) det->centre_px = *uv;
  if (snr < o_.min_snr) {
    det->reason = Reason::kLowSnr;
    return;
  }
  const double cap = 2.0 * kPi * (1.0 - std::cos(fit->rho));
  det->inside_fraction = CapInsideImage(fit->axis, fit->rho, pixel) ? 1.0 : std::min(1.0, PredictedInImage(fit->axis, fit->rho) / cap);

  // The covariance: the residual noise, once where the sensor explains it, correlated beyond.
  const double s2 = fit->sigma * fit->sigma, s0 = o_.fit.prior_sigma;
  const double noise = s2 + (o_.edge_correlation_px - 1.0) * std::max(0.0, s2 - pred_var - s0 * s0);
  Eigen::Matrix3d cov = noise * fit->unit_cov;
  cov += Eigen::Vector3d(std::pow(o_.direction_floor_px * pixel, 2), std::pow(o_.direction_floor_px * pixel, 2),
                         std::pow(o_.radius_floor_px * pixel, 2)).asDiagonal();
  cov *= o_.covariance_scale * o_.covariance_scale;
  // The eye's sweep over the exposure smears the disc along it (the efference copy tells how far).
  const double sweep = EyeSweep(frame, fit->axis);
  det->smear = sweep / (2.0 * fit->rho);
  cov(2, 2) += std::pow(0.3 * sweep, 2);
  cov.topLeftCorner<2, 2>() += Eigen::Matrix2d::Identity() * std::pow(0.25 * sweep, 2);
  double inflate = 1.0;
  if (det->inside_fraction < 0.995) {
    det->reason = Reason::kAtBorder;
    if (det->inside_fraction < o_.min_inside_fraction) return;
    inflate = o_.degraded_inflation;
  } else if (det->smear > o_.smear_above) {
    det->reason = Reason::kSmeared;
    if (det->smear > o_.max_smear) return;
    inflate = o_.degraded_inflation;
  }
  cov *= inflate * inflate;
  det->measurement = ToMeasurement(fit->axis, fit->rho, cov, frame);
}

}  // namespace eyecatch::perception
