// The detector: its construction (each pixel's ray, footprint and solid angle, the pooling scales),
// the search (steps 1-2 of ball_detector.h: segmentation, components, the choice of blob) and the
// measurement from a cone. The measurement of the chosen blob is clean_measure.cc's (a clean image)
// or pooled_measure.cc's (a noisy sensor); the options' checks are detector_options.cc's.

#include "perception/ball_detector.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <utility>

#include "core/check.h"
#include "core/eye_coordinates.h"
#include "core/units.h"
#include "perception/internal/binned_camera.h"
#include "perception/internal/chroma_classifier.h"
#include "perception/internal/detector_impl.h"

namespace eyecatch::perception {

using internal::Blob;
using internal::Components;
using internal::PixelGeometry;
using internal::Window;

namespace {

bool SameWindow(const Window& a, const Window& b) {
  return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height;
}

}  // namespace

namespace {

// The largest distance of the chromaticity of a colour drawn within +- jitter of c on each linear
// channel (clamped to [0, 1], as trials draw it) from c's: at a corner of the box.
double ChromaShift(const Eigen::Vector3d& c, double jitter) {
  if (!(jitter > 0)) return 0.0;
  const Eigen::Vector3d q = c / c.sum();
  double most = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::Vector3d d;
    for (int j = 0; j < 3; ++j) d[j] = std::clamp(c[j] + ((corner >> j) & 1 ? jitter : -jitter), 0.0, 1.0);
    if (d.sum() > 0) most = std::max(most, (d / d.sum() - q).norm());
  }
  return most;
}

// The tolerance for a pixel of the nominal ball: the chromaticity distance plus what the drawn colour
// may differ by.
double Tolerance(const DetectorOptions& o) { return o.chroma_tolerance + ChromaShift(o.ball_color, o.color_jitter); }

// RMS of the drawn radius about the nominal one, relative to it: uniform on [lo, hi].
double RadiusRelSigma(const DetectorOptions& o) {
  if (!(o.radius_max_m > 0)) return 0.0;
  const double lo = o.radius_min_m, hi = o.radius_max_m, mid = 0.5 * (lo + hi);
  return std::sqrt((hi - lo) * (hi - lo) / 12.0 + (mid - o.ball_radius_m) * (mid - o.ball_radius_m)) / o.ball_radius_m;
}

// A linear value as the sRGB byte that encodes it.
std::uint8_t SrgbByte(double x) {
  const double s = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
}

// Each pixel's ray, its steps across the pixel, solid angle, size and reach (zero where invalid).
std::vector<internal::PixelGeometry> PixelGeometries(const CameraModel& camera) {
  const int W = camera.width(), H = camera.height();
  std::vector<internal::PixelGeometry> px(static_cast<std::size_t>(W) * H);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector2d uv(x, y);
      if (!camera.IsValidPixel(uv)) continue;
      internal::PixelGeometry& p = px[static_cast<std::size_t>(y) * W + x];
      const Eigen::Vector3d du = camera.PixelToRay(uv + Eigen::Vector2d(0.5, 0)) - camera.PixelToRay(uv - Eigen::Vector2d(0.5, 0));
      const Eigen::Vector3d dv = camera.PixelToRay(uv + Eigen::Vector2d(0, 0.5)) - camera.PixelToRay(uv - Eigen::Vector2d(0, 0.5));
      p.ray = camera.PixelToRay(uv).cast<float>();
      p.d_du = du.cast<float>();
      p.d_dv = dv.cast<float>();
      p.solid_angle = static_cast<float>(du.cross(dv).norm());
      p.size = static_cast<float>(std::max(du.norm(), dv.norm()));
      p.reach = static_cast<float>(du.norm() + dv.norm());
    }
  }
  return px;
}

// The cone about the visual axis that the image holds: the least angle of its border, sampled every
// quarter pixel, less two of its pixels for the gaps between samples (0 when the axis is not in the
// image). Exact for the models here, whose image is star-shaped about the axis; past its last valid
// pixel the foveated retina sees nothing further out.
double InscribedAngle(const CameraModel& camera) {
  const auto centre = camera.RayToPixel(Eigen::Vector3d::UnitX());
  if (!centre || !camera.IsValidPixel(*centre)) return 0.0;
  const int W = camera.width(), H = camera.height();
  double least = 0.5 * kPi;
  auto probe = [&](double u, double v) {
    const Eigen::Vector2d uv(u, v);
    if (!camera.IsValidPixel(uv)) return;
    const double angle = std::acos(std::clamp(camera.PixelToRay(uv).x(), -1.0, 1.0));
    least = std::min(least, angle - 2.0 * camera.PixelAngularSize(uv));
  };
  for (int i = 0; i <= 4 * W; ++i) probe(-0.5 + 0.25 * i, -0.5), probe(-0.5 + 0.25 * i, H - 0.5);
  for (int j = 0; j <= 4 * H; ++j) probe(-0.5, -0.5 + 0.25 * j), probe(W - 0.5, -0.5 + 0.25 * j);
  return std::max(0.0, least);
}

}  // namespace

BallDetector::Impl::~Impl() = default;  // binned_'s Binned is complete here (detector_impl.h)

BallDetector::Impl::Impl(const CameraModel& camera, const DetectorOptions& options)
    : camera_(camera), o_(options),
      chroma_(options.ball_color, Tolerance(options), options.min_brightness),
      W_(camera.width()), H_(camera.height()), c_ball_(options.ball_color.normalized().cast<float>()) {
  std::string why;
  EYECATCH_CHECK(options.IsValid(&why), why);
  // OpenCV would split the labelling of a few hundred pixels over its thread pool, whose wake-ups cost
  // more than the labelling (8% of a gated detection); the simulator parallelises over tiles and
  // trials instead. Set once per process, before the first detection (the call is not thread-safe).
  static std::once_flag sequential_opencv;
  std::call_once(sequential_opencv, [] { cv::setNumThreads(0); });
  px_ = PixelGeometries(camera);
  if (options.noise_model == NoiseModel::kNeural) {
    neural_.emplace(options.neural);
  } else if (options.image_acuity_rad > 0) {
    NeuralNoiseOptions acuity = options.neural;
    acuity.acuity_rad = options.image_acuity_rad;
    acuity.e2_rad = std::numeric_limits<double>::infinity();
    acuity.depth_weber = 0.0;
    neural_.emplace(acuity);
  }
  radius_rel_sigma_ = RadiusRelSigma(options);
  tolerance_ = Tolerance(options);
  // Pool when one pixel of the ball at half its albedo's brightness is too noisy to tell its colour:
  // over (2k + 1)^2 pixels the chromaticity noise falls by 2k + 1, to tolerance / pool_sigmas.
  const double tolerance = Tolerance(options);
  const double sigma_px = options.sensor.ChromaSigma(0.5 * options.ball_color);
  if (sigma_px * options.pool_sigmas > tolerance) {
    const double side = sigma_px * options.pool_sigmas / tolerance;
    pool_k_ = std::clamp(static_cast<int>(std::ceil(0.5 * (side - 1.0))), 1, options.max_pool_radius);
    for (int k = 1; k <= options.max_pool_radius; ++k) {
      // The pooled pixels' remaining noise widens the tolerance (two of its sigmas).
      const double left = 2.0 * sigma_px / (2 * k + 1);
      pooled_chroma_.emplace_back(options.ball_color, std::hypot(tolerance, left), options.min_brightness);
    }
    pooled_to_srgb_.resize(4097), unclamp_.resize(4097);
    for (int i = 0; i <= 4096; ++i) {
      const double x = options.sensor.Unclamp(i / 4096.0);
      unclamp_[static_cast<std::size_t>(i)] = static_cast<float>(x);
      pooled_to_srgb_[static_cast<std::size_t>(i)] = SrgbByte(x);
    }
  }
  linear_to_srgb_.resize(4097);
  for (int i = 0; i <= 4096; ++i) linear_to_srgb_[static_cast<std::size_t>(i)] = SrgbByte(i / 4096.0);
  inscribed_rad_ = InscribedAngle(camera);
}

Window BallDetector::Impl::GateWindow(const Gate& gate) const {
  // The gate's ellipse at gate_sigmas, plus the ball's radius and a margin for the edge band.
  const double k = o_.gate_sigmas;
  const double hx = k * std::sqrt(gate.cov_px(0, 0)) + gate.radius_px + 6.0;
  const double hy = k * std::sqrt(gate.cov_px(1, 1)) + gate.radius_px + 6.0;
  const int x0 = std::max(0, static_cast<int>(std::floor(gate.uv.x() - hx)));
  const int y0 = std::max(0, static_cast<int>(std::floor(gate.uv.y() - hy)));
  const int x1 = std::min(W_, static_cast<int>(std::ceil(gate.uv.x() + hx)) + 1);
  const int y1 = std::min(H_, static_cast<int>(std::ceil(gate.uv.y() + hy)) + 1);
  if (x1 <= x0 || y1 <= y0) return {0, 0, 0, 0};
  return {x0, y0, x1 - x0, y1 - y0};
}

Components BallDetector::Impl::Label(const ImageView<const std::uint8_t>& rgb, const Window& w,
                                     const internal::ChromaClassifier& chroma) const {
  if (w.area() == 0) return Components{w, {}, {}, {}};
  // The mask in storage kept per thread across detections (allocating it cost more than labelling a
  // few hundred pixels).
  thread_local std::vector<std::uint8_t> mask_store;
  mask_store.resize(static_cast<std::size_t>(w.area()));
  const Window set = chroma.Classify(rgb, w, mask_store.data());
  return Label(internal::ClassifiedWindow{w, mask_store.data(), set});
}

Components BallDetector::Impl::Label(const internal::ClassifiedWindow& classified) const {
  const Window& w = classified.window;
  const Window& set = classified.set;
  Components c;
  c.window = w;
  if (set.area() == 0) return c;
  // The labels and statistics kept per thread as the mask is: the labels stay valid until the next Label.
  thread_local std::vector<std::int32_t> label_store;
  thread_local cv::Mat stats, centroids;
  const cv::Mat mask(w.height, w.width, CV_8U, const_cast<std::uint8_t*>(classified.mask));
  // Label only the box that holds ball-coloured pixels (usually a few percent of the window).
  c.labelled = {w.x + set.x, w.y + set.y, set.width, set.height};
  label_store.resize(static_cast<std::size_t>(set.area()));
  c.labels = cv::Mat(set.height, set.width, CV_32S, label_store.data());
  const int n = cv::connectedComponentsWithStats(mask(cv::Rect(set.x, set.y, set.width, set.height)), c.labels, stats,
                                                 centroids, 8, CV_32S);
  const int ox = w.x + set.x, oy = w.y + set.y;
  c.blobs.reserve(static_cast<std::size_t>(n));
  for (int i = 1; i < n; ++i) {
    Blob b;
    b.label = i;
    b.x0 = ox + stats.at<int>(i, cv::CC_STAT_LEFT);
    b.y0 = oy + stats.at<int>(i, cv::CC_STAT_TOP);
    b.x1 = b.x0 + stats.at<int>(i, cv::CC_STAT_WIDTH);
    b.y1 = b.y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT);
    b.pixels = stats.at<int>(i, cv::CC_STAT_AREA);
    b.centroid = Eigen::Vector2d(ox + centroids.at<double>(i, 0), oy + centroids.at<double>(i, 1));
    c.blobs.push_back(b);
  }
  return c;
}

Detection BallDetector::Impl::Detect(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                                     const std::optional<Gate>& gate) const {
  EYECATCH_CHECK(rgb.width() == W_ && rgb.height() == H_ && rgb.channels() == 3, "image does not match the camera");
  const int k_max = PoolingRadius(gate);
  if (k_max == 0) {
    // A ball predicted large is measured at its scale first. The full image decides where that fails,
    // the ball seen is not at that scale (smaller than predicted, or a sliver of it: an arc of a few
    // bins cannot tell a hidden ball from a small one) or not a clean disc (DetectorOptions).
    if (const int s = gate ? Binning(gate->radius_px) : 1; s > 1) {
      Detection det = DetectBinned(rgb, frame, *gate, s);
      if (AtBinnedScale(det, s, frame)) return det;
    }
    Detection det = DetectAt(rgb, frame, gate, 0, internal::Search::kWidenToImage);
    // A streak too faint for the colour test (or too long for its measurement).
    if (frame.exposure_s > 0 && o_.faint_streaks && !det.measurement &&
        (det.reason == Reason::kNoBlob || det.reason == Reason::kSmeared)) {
      Detection faint = DetectFaintStreak(rgb, frame, gate);
      if (faint.measurement) return faint;
    }
    return det;
  }
  // Pooled: from the scale the noise asks for down to half of it. A box wider than the ball mixes the
  // background into its colour (a dim ball against a bright sky is lost at once), a narrower one keeps
  // more noise: the first scale that measures the ball decides; else the most telling failure.
  std::optional<Detection> failed;
  for (int k = k_max; k >= std::max(1, k_max / 2); --k) {
    Detection det = DetectAt(rgb, frame, gate, k, internal::Search::kWindowOnly);
    if (det.measurement) return det;
    if (!failed || (failed->reason == Reason::kNoBlob && det.reason != Reason::kNoBlob)) failed = std::move(det);
  }
  // Ungated, a ball smaller than the box is lost in it: its evidence at its own scale (matched_search.cc),
  // from the smallest scale up. Searched over the whole image at several scales, chance and the
  // background's edges find some patch that passes min_snr: the measurement must reach matched_min_snr.
  for (int r = 1; !gate && o_.matched_z > 0 && r <= o_.max_pool_radius; r += (r + 1) / 2) {
    Detection det = DetectAt(rgb, frame, gate, r, internal::Search::kWindowOnly, nullptr, r);
    if (det.measurement && det.snr >= o_.matched_min_snr) return det;
  }
  return *failed;
}

const internal::Blob* BallDetector::Impl::ChooseBlob(const Components& c, const std::optional<Gate>& gate, int k,
                                                     double* gate_distance) const {
  const Blob* best = nullptr;
  double best_d2 = INFINITY;
  // Without a prediction: the blob nearest the visual axis, where the eye fixates (among those of
  // choice_min_px pixels or more, else the largest: a fragment of a streak is not the ball).
  double best_ecc = INFINITY;
  for (const Blob& b : c.blobs) {
    if (gate) {
      const double d2 = gate->Distance2(b.centroid);
      if (d2 < best_d2) best_d2 = d2, best = &b;
      continue;
    }
    // Pooled, noise leaves small specks of chance colour anywhere: the most evidence wins.
    if (k > 0) {
      const auto evidence = [](const Blob& x) { return x.evidence > 0.0 ? x.evidence : x.pixels; };
      if (!best || evidence(b) > evidence(*best)) best = &b;
      continue;
    }
    const Eigen::Vector2d uv = b.centroid.array().round().matrix();
    const double ecc = b.pixels >= o_.choice_min_px
                           ? std::acos(std::clamp(static_cast<double>(At(static_cast<int>(uv.x()), static_cast<int>(uv.y())).ray.x()), -1.0, 1.0))
                           : INFINITY;
    if (!best || ecc < best_ecc || (ecc == best_ecc && b.pixels > best->pixels)) best = &b, best_ecc = ecc;
  }
  *gate_distance = gate ? std::sqrt(best_d2) : 0.0;
  return best;
}

bool BallDetector::Impl::CutByWindow(const Blob& b, const Window& w) const {
  const int m = 4;
  return (b.x0 - m < w.x && w.x > 0) || (b.y0 - m < w.y && w.y > 0) || (b.x1 + m > w.x + w.width && w.x + w.width < W_) ||
         (b.y1 + m > w.y + w.height && w.y + w.height < H_);
}

Detection BallDetector::Impl::DetectAt(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                                       const std::optional<Gate>& gate, int k, internal::Search search,
                                       const internal::ClassifiedWindow* classified, int matched_r) const {
  const Window full{0, 0, W_, H_};
  Detection det;
  // With a noisy sensor the segmentation runs on the image pooled over (2k + 1)^2 pixels (the
  // measurement then on the raw one).
  auto label = [&](const Window& w) {
    if (classified && SameWindow(w, classified->window)) return Label(*classified);
    if (matched_r > 0) return LabelMatched(rgb, w, matched_r);
    return k > 0 ? LabelPooled(rgb, w, k) : Label(rgb, w, chroma_);
  };
  Components comps = label(gate ? GateWindow(*gate) : full);
  // Nothing ball-coloured where the gate looks: search the whole image, so that the reason says
  // whether there is no ball at all or one where it was not expected. Pooled, chance specks of the
  // ball's colour lie anywhere: the whole image would say nothing.
  const bool widen = search == internal::Search::kWidenToImage;
  if (comps.blobs.empty() && !SameWindow(comps.window, full) && widen) comps = label(full);
  const Blob* best = ChooseBlob(comps, gate, k, &det.gate_distance);
  // The window cuts the chosen blob: look again at the whole image (not pooled: see above; binned,
  // the full image decides), or, where the search may not widen, no blob.
  if (best && !SameWindow(comps.window, full) && k == 0 && CutByWindow(*best, comps.window)) {
    if (!widen) {
      det.reason = Reason::kNoBlob;
      return det;
    }
    comps = label(full);
    best = ChooseBlob(comps, gate, k, &det.gate_distance);
  }
  det.blobs = static_cast<int>(comps.blobs.size());
  if (!best) {
    det.reason = Reason::kNoBlob;
    return det;
  }
  det.gated = gate.has_value();
  det.centre_px = best->centroid;
  det.area_px = best->pixels;
  det.radius_px = std::sqrt(det.area_px / kPi);
  if (gate && det.gate_distance > o_.gate_sigmas) {
    det.reason = Reason::kOutsideGate;
    return det;
  }
  if (k > 0) {
    MeasurePooled(rgb, comps, *best, frame, k, &det);
  } else {
    Measure(rgb, comps, *best, frame, &det);
  }
  return det;
}

CapFitOptions BallDetector::Impl::FitOptions(double pixel) const {
  CapFitOptions fit_options = o_.fit;
  fit_options.tolerance_rad = o_.fit_tolerance_px * pixel;
  return fit_options;
}

double BallDetector::Impl::EyeSweep(const FrameInfo& frame, const Eigen::Vector3d& axis) const {
  if (!frame.X_WE_open) return 0.0;
  const Eigen::AngleAxisd turn(Eigen::Quaterniond(frame.X_WE.linear()).inverse() *
                               Eigen::Quaterniond(frame.X_WE_open->linear()));
  return turn.angle() * turn.axis().cross(axis).norm();
}

void BallDetector::Impl::SetMeasurement(const Eigen::Vector3d& axis, double rho, const Eigen::Matrix3d& cov,
                                        const FrameInfo& frame, Detection* det) const {
  // The measurement in z = [az, el, range], range = R / sin(rho), and its covariance by the Jacobian.
  const double R = o_.ball_radius_m;
  const double range = R / std::sin(rho);
  BallMeasurement m;
  m.t_s = frame.t_s;
  m.X_WE = frame.X_WE;
  if (frame.X_WE_open && frame.exposure_s > 0) {  // made at mid-exposure (see FrameInfo)
    m.t_s = frame.t_s - 0.5 * frame.exposure_s;
    const Eigen::Quaterniond q_open(frame.X_WE_open->linear()), q_close(frame.X_WE.linear());
    m.X_WE.linear() = q_open.slerp(0.5, q_close).toRotationMatrix();
    m.X_WE.translation() = 0.5 * (frame.X_WE_open->translation() + frame.X_WE.translation());
  }
  m.z = EyeSphericalFromPoint<double>(Eigen::Vector3d(axis * range));
  const double cos_el = std::max(0.05, std::cos(m.z[1]));
  const Eigen::Matrix3d J = Eigen::Vector3d(1.0 / cos_el, 1.0, -range * range * std::cos(rho) / R).asDiagonal();
  m.R = J * cov * J.transpose();
  m.R(2, 2) += std::pow(o_.depth_weber * range, 2);
  // The ball's size is known only to its range (vary.ball_radius_m): range scales with it.
  m.size_range_m = range;
  m.size_scale_var = radius_rel_sigma_ * radius_rel_sigma_;
  m.R(2, 2) += m.size_scale_var * range * range;
  if (o_.retinal_motion && det->streak && frame.X_WE_open && frame.exposure_s > 0) {
    RetinalMotion& motion = m.motion.emplace();
    motion.exposure_s = frame.exposure_s;
    motion.X_WE_open = *frame.X_WE_open, motion.X_WE_close = frame.X_WE;
    motion.rate = det->streak->d_azel / frame.exposure_s;
    motion.R = det->streak->cov / (frame.exposure_s * frame.exposure_s);
  }
  det->image_measurement = m;
  det->measurement = neural_ ? neural_->Apply(m, frame.frame_index) : m;
}

BallDetector::BallDetector(const CameraModel& camera, const DetectorOptions& options)
    : impl_(std::make_unique<Impl>(camera, options)) {}
BallDetector::~BallDetector() = default;
BallDetector::BallDetector(BallDetector&&) noexcept = default;

Detection BallDetector::Detect(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                               const std::optional<Gate>& gate) const {
  return impl_->Detect(rgb, frame, gate);
}
BallDetector::PixelWindow BallDetector::GateWindow(const Gate& gate) const {
  const internal::Window w = impl_->GateWindow(gate);
  return {w.x, w.y, w.width, w.height};
}
const CameraModel& BallDetector::camera() const { return impl_->camera_; }
const DetectorOptions& BallDetector::options() const { return impl_->o_; }

}  // namespace eyecatch::perception
