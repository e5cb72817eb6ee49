#include "perception/ball_detector.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/check.h"
#include "core/eye_coordinates.h"
#include "core/float_math.h"
#include "core/units.h"
#include "perception/internal/arc_search.h"
#include "perception/internal/chroma_classifier.h"
#include "perception/internal/detector_impl.h"
#include "perception/internal/edge_coverage.h"

namespace eyecatch::perception {

using internal::Blob;
using internal::Components;
using internal::PixelGeometry;
using internal::Window;

namespace {

// cos and sin of 2 pi k / 32, k = 0..31 (the cap's edge is probed at these angles).
const std::array<std::array<double, 2>, 32> kCircle32 = [] {
  std::array<std::array<double, 2>, 32> t{};
  for (int k = 0; k < 32; ++k) {
    const double phi = 2.0 * kPi * k / 32;
    t[k] = {std::cos(phi), std::sin(phi)};
  }
  return t;
}();

struct ElongationTerms {
  std::vector<double> t00, t01, t11;
};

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

// The pixels the coverage covers, as planes for the kernel: sized for the box up front and written
// by index (a push_back per plane and pixel would check fifteen capacities each time).
struct CoveredPixels {
  std::array<std::vector<float>, 9> plane;  // ray, d_du, d_dv: x, y, z of each
  std::vector<double> alpha, wa;            // alpha, alpha Omega
  std::vector<double> omega2;               // Omega^2 in the edge band, else 0
  std::vector<int> u, v;                    // image coordinates
  std::size_t n = 0;
  void Start(std::size_t capacity) {
    n = 0;
    if (wa.size() >= capacity) return;
    for (auto& p : plane) p.resize(capacity);
    alpha.resize(capacity), wa.resize(capacity), omega2.resize(capacity), u.resize(capacity), v.resize(capacity);
  }
  std::size_t size() const { return n; }
  void Add(const PixelGeometry& g, float a, int x, int y, bool in_band) {
    for (int c = 0; c < 3; ++c) plane[c][n] = g.ray[c], plane[3 + c][n] = g.d_du[c], plane[6 + c][n] = g.d_dv[c];
    alpha[n] = a, wa[n] = static_cast<double>(a) * g.solid_angle;
    omega2[n] = in_band ? static_cast<double>(g.solid_angle) * g.solid_angle : 0.0;
    u[n] = x, v[n] = y;
    ++n;
  }
  void Elongation(const Eigen::Vector3d& axis, const Eigen::Vector3d& t_az, const Eigen::Vector3d& t_el,
                  ElongationTerms* t) const {
    t->t00.resize(size()), t->t01.resize(size()), t->t11.resize(size());
    const float* planes[9];
    for (int c = 0; c < 9; ++c) planes[c] = plane[c].data();
    ElongationKernel(static_cast<int>(size()), axis.data(), t_az.data(), t_el.data(), planes, wa.data(),
                     t->t00.data(), t->t01.data(), t->t11.data());
  }
};

bool SameWindow(const Window& a, const Window& b) {
  return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height;
}

}  // namespace

const char* NoiseModelName(NoiseModel model) { return model == NoiseModel::kNeural ? "neural" : "image"; }

bool DetectorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(ball_radius_m > 0)) return fail("ball_radius_m must be > 0");
  if (!(ball_color.minCoeff() >= 0 && ball_color.sum() > 0)) return fail("ball_color must be non-negative, not black");
  if (min_blob_px < 1) return fail("min_blob_px must be >= 1");
  if (!(chroma_tolerance > 0 && chroma_tolerance < 1)) return fail("chroma_tolerance must be in (0, 1)");
  if (!(min_brightness >= 0)) return fail("min_brightness must be >= 0");
  if (!(gate_sigmas > 0)) return fail("gate_sigmas must be > 0");
  if (!fit.IsValid(why)) return false;
  if (!(covariance_scale > 0)) return fail("covariance_scale must be > 0");
  if (!(depth_weber >= 0)) return fail("depth_weber must be >= 0");
  if (!(min_inside_fraction > 0 && min_inside_fraction <= 1)) return fail("min_inside_fraction must be in (0, 1]");
  if (!(min_visible_fraction > 0 && min_visible_fraction <= occluded_below && occluded_below <= 1)) {
    return fail("need 0 < min_visible_fraction <= occluded_below <= 1");
  }
  if (!(smear_above >= 0 && smear_above <= max_smear)) return fail("need 0 <= smear_above <= max_smear");
  if (noise_model == NoiseModel::kNeural && !neural.IsValid(why)) return false;
  if (!(image_acuity_rad >= 0)) return fail("image_acuity_rad must be >= 0");
  if (!(color_jitter >= 0 && color_jitter <= 1)) return fail("color_jitter must be in [0, 1]");
  if (!(radius_min_m >= 0 && radius_max_m >= radius_min_m)) return fail("need 0 <= radius_min_m <= radius_max_m");
  if (!sensor.IsValid(why)) return false;
  if (!(pool_sigmas > 0)) return fail("pool_sigmas must be > 0");
  if (max_pool_radius < 1 || max_pool_radius > 16) return fail("max_pool_radius must be in [1, 16]");
  if (!(min_snr > 0)) return fail("min_snr must be > 0");
  if (!(pooled_floor_px >= 0 && pooled_floor_rel >= 0)) return fail("pooled floors must be >= 0");
  return true;
}

const char* ReasonName(Reason reason) {
  switch (reason) {
    case Reason::kNone: return "";
    case Reason::kNoBlob: return "no_blob";
    case Reason::kTooSmall: return "too_small";
    case Reason::kAtBorder: return "at_border";
    case Reason::kOutsideGate: return "outside_gate";
    case Reason::kOccluded: return "occluded";
    case Reason::kSmeared: return "smeared";
    case Reason::kLowSnr: return "low_snr";
    case Reason::kSuppressed: return "suppressed";
  }
  return "?";
}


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

}  // namespace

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
  px_.resize(static_cast<std::size_t>(W_) * H_);
  for (int y = 0; y < H_; ++y) {
    for (int x = 0; x < W_; ++x) {
      const Eigen::Vector2d uv(x, y);
      if (!camera.IsValidPixel(uv)) continue;
      PixelGeometry& p = px_[static_cast<std::size_t>(y) * W_ + x];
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
      const double s = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
      pooled_to_srgb_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
  }
  // The cone about the visual axis that the image holds: the least angle of its border, sampled every
  // quarter pixel, less two of its pixels for the gaps between samples. Exact for the models here,
  // whose image is star-shaped about the axis; past its last valid pixel the foveated retina sees
  // nothing further out.
  if (const auto centre = camera.RayToPixel(Eigen::Vector3d::UnitX()); centre && camera.IsValidPixel(*centre)) {
    double least = 0.5 * kPi;
    auto probe = [&](double u, double v) {
      const Eigen::Vector2d uv(u, v);
      if (!camera.IsValidPixel(uv)) return;
      const double angle = std::acos(std::clamp(camera.PixelToRay(uv).x(), -1.0, 1.0));
      least = std::min(least, angle - 2.0 * camera.PixelAngularSize(uv));
    };
    for (int i = 0; i <= 4 * W_; ++i) probe(-0.5 + 0.25 * i, -0.5), probe(-0.5 + 0.25 * i, H_ - 0.5);
    for (int j = 0; j <= 4 * H_; ++j) probe(-0.5, -0.5 + 0.25 * j), probe(W_ - 0.5, -0.5 + 0.25 * j);
    inscribed_rad_ = std::max(0.0, least);
  }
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
  Components c;
  c.window = w;
  if (w.area() == 0) return c;
  // The mask, labels and statistics in storage kept per thread across detections (allocating them
  // cost more than labelling a few hundred pixels): the labels stay valid until the next Label.
  thread_local std::vector<std::uint8_t> mask_store;
  thread_local std::vector<std::int32_t> label_store;
  thread_local cv::Mat stats, centroids;
  mask_store.resize(static_cast<std::size_t>(w.area()));
  cv::Mat mask(w.height, w.width, CV_8U, mask_store.data());
  const Window set = chroma.Classify(rgb, w, mask_store.data());
  if (set.area() == 0) return c;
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
  if (k_max == 0) return DetectAt(rgb, frame, gate, 0);
  // Pooled: from the scale the noise asks for down to half of it. A box wider than the ball mixes the
  // background into its colour (a dim ball against a bright sky is lost at once), a narrower one keeps
  // more noise: the first scale that measures the ball decides; else the most telling failure.
  std::optional<Detection> failed;
  for (int k = k_max; k >= std::max(1, k_max / 2); --k) {
    Detection det = DetectAt(rgb, frame, gate, k);
    if (det.measurement) return det;
    if (!failed || (failed->reason == Reason::kNoBlob && det.reason != Reason::kNoBlob)) failed = std::move(det);
  }
  return *failed;
}

Detection BallDetector::Impl::DetectAt(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                                       const std::optional<Gate>& gate, int k) const {
  const Window full{0, 0, W_, H_};
  Detection det;
  // With a noisy sensor the segmentation runs on the image pooled over (2k + 1)^2 pixels (the
  // measurement then on the raw one).
  auto label = [&](const Window& w) { return k > 0 ? LabelPooled(rgb, w, k) : Label(rgb, w, chroma_); };
  Components comps = label(gate ? GateWindow(*gate) : full);
  // Nothing ball-coloured where the gate looks: search the whole image, so that the reason says
  // whether there is no ball at all or one where it was not expected. Pooled, chance specks of the
  // ball's colour lie anywhere: the whole image would say nothing.
  if (comps.blobs.empty() && !SameWindow(comps.window, full) && k == 0) comps = label(full);

  auto choose = [&](const Components& c) -> const Blob* {
    const Blob* best = nullptr;
    double best_d2 = INFINITY;
    // Without a prediction: the blob nearest the visual axis, where the eye fixates (among those of
    // min_blob_px pixels or more, else the largest).
    double best_ecc = INFINITY;
    for (const Blob& b : c.blobs) {
      if (gate) {
        const double d2 = gate->Distance2(b.centroid);
        if (d2 < best_d2) best_d2 = d2, best = &b;
        continue;
      }
      // Pooled, noise leaves small specks of chance colour anywhere: the most evidence wins.
      if (k > 0) {
        if (!best || b.pixels > best->pixels) best = &b;
        continue;
      }
      const Eigen::Vector2d uv = b.centroid.array().round().matrix();
      const double ecc = b.pixels >= o_.min_blob_px
                             ? std::acos(std::clamp(static_cast<double>(At(static_cast<int>(uv.x()), static_cast<int>(uv.y())).ray.x()), -1.0, 1.0))
                             : INFINITY;
      if (!best || ecc < best_ecc || (ecc == best_ecc && b.pixels > best->pixels)) best = &b, best_ecc = ecc;
    }
    det.gate_distance = gate ? std::sqrt(best_d2) : 0.0;
    return best;
  };
  const Blob* best = choose(comps);
  // The window cuts the chosen blob: look again at the whole image (not pooled: see above).
  if (best && !SameWindow(comps.window, full) && k == 0) {
    const Window& w = comps.window;
    const int m = 4;
    const bool cut = (best->x0 - m < w.x && w.x > 0) || (best->y0 - m < w.y && w.y > 0) ||
                     (best->x1 + m > w.x + w.width && w.x + w.width < W_) ||
                     (best->y1 + m > w.y + w.height && w.y + w.height < H_);
    if (cut) {
      comps = label(full);
      best = choose(comps);
    }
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

bool BallDetector::Impl::CapInsideImage(const Eigen::Vector3d& axis, double rho, double pixel) const {
  const double r = std::min(0.5 * kPi, rho + 1.5 * pixel);
  // Wholly inside the cone the image holds, so are the probes (each within r of the axis).
  if (std::acos(std::clamp(axis.x(), -1.0, 1.0)) + r < inscribed_rad_) return true;
  Eigen::Vector3d t1, t2;
  AzElTangents(axis, &t1, &t2);
  const double cos_r = std::cos(r), sin_r = std::sin(r);
  for (int k = 0; k < 32; ++k) {
    const auto uv = camera_.RayToPixel(cos_r * axis + sin_r * (kCircle32[k][0] * t1 + kCircle32[k][1] * t2));
    if (!uv || !camera_.IsValidPixel(*uv)) return false;
  }
  return true;
}

double BallDetector::Impl::PredictedInImage(const Eigen::Vector3d& axis, double rho) const {
  // The cap's bounding box in the image, from points just outside its edge.
  double u0 = W_, v0 = H_, u1 = -1, v1 = -1;
  Eigen::Vector3d t1, t2;
  AzElTangents(axis, &t1, &t2);
  bool off_image = false;
  const auto centre = camera_.RayToPixel(axis);
  const double margin = 2.0 * (centre ? camera_.PixelAngularSize(*centre) : 0.01);
  const double r = std::min(0.5 * kPi, rho + margin), cos_r = std::cos(r), sin_r = std::sin(r);
  for (int k = 0; k < 32; ++k) {
    const Eigen::Vector3d d = cos_r * axis + sin_r * (kCircle32[k][0] * t1 + kCircle32[k][1] * t2);
    const auto uv = camera_.RayToPixel(d);
    if (!uv) {
      off_image = true;
      continue;
    }
    u0 = std::min(u0, uv->x()), v0 = std::min(v0, uv->y()), u1 = std::max(u1, uv->x()), v1 = std::max(v1, uv->y());
  }
  if (centre) {
    u0 = std::min(u0, centre->x()), v0 = std::min(v0, centre->y());
    u1 = std::max(u1, centre->x()), v1 = std::max(v1, centre->y());
  }
  // Cut by the border: the box runs to the image edge on the side(s) where points fell off.
  if (off_image) {
    if (u1 < 0) return 0.0;
    u0 = std::min(u0, 0.0), v0 = std::min(v0, 0.0), u1 = std::max(u1, W_ - 1.0), v1 = std::max(v1, H_ - 1.0);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u0)) - 1), y0 = std::max(0, static_cast<int>(std::floor(v0)) - 1);
  const int x1 = std::min(W_ - 1, static_cast<int>(std::ceil(u1)) + 1), y1 = std::min(H_ - 1, static_cast<int>(std::ceil(v1)) + 1);
  const Eigen::Vector3f a = axis.cast<float>();
  double sum = 0.0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const PixelGeometry& p = At(x, y);
      if (p.solid_angle == 0.0f) continue;
      const double phi = std::acos(std::clamp(static_cast<double>(a.dot(p.ray)), -1.0, 1.0));
      if (phi < rho - 2.0 * p.size) {
        sum += p.solid_angle;
      } else if (phi < rho + 2.0 * p.size) {
        CoverageSample s{p.ray, p.d_du, p.d_dv, p.solid_angle, 0.0f, false};
        sum += CapCoverage(s, axis, rho) * p.solid_angle;
      }
    }
  }
  return sum;
}

void BallDetector::Impl::Measure(const ImageView<const std::uint8_t>& rgb, const Components& comps, const Blob& blob,
                                 const FrameInfo& frame, Detection* det) const {
  // Region of interest: the blob with a margin for the edge band and the background ring, and for a
  // streak's tail (internal/edge_coverage.h: grown up to max_smear blob sizes), widened while the tail
  // reaches its edge.
  const Window& win = comps.window;
  const int blob_size = std::max(blob.x1 - blob.x0, blob.y1 - blob.y0);
  // Only a frame with an exposure has tails to look for (a still one keeps its sharp edges as before).
  const int max_growth = frame.exposure_s > 0 ? std::min(64, static_cast<int>(std::ceil(o_.max_smear * blob_size)) + 2) : 0;
  int x0 = 0, y0 = 0, w = 0, h = 0;
  // Kept per thread across detections, as the coverage's own scratch (internal/edge_coverage.h).
  thread_local internal::EdgeCoverage cov_px;
  thread_local std::vector<std::uint8_t> in_blob, other;
  // The ring lies within 4 px of the blob; a tail is taken to go on when it comes within 5 px of the
  // region's edge, so a region that may grow one starts with the band 5 px inside it.
  for (int pad = max_growth > 0 ? 6 : 4;; pad *= 2) {
    x0 = std::max(win.x, blob.x0 - pad), y0 = std::max(win.y, blob.y0 - pad);
    const int x1 = std::min(win.x + win.width, blob.x1 + pad), y1 = std::min(win.y + win.height, blob.y1 + pad);
    w = x1 - x0, h = y1 - y0;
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
    internal::MeasureCoverage(rgb, x0, y0, w, h, in_blob, other, chroma_, max_growth, &cov_px);
    const bool whole_window = x0 == win.x && y0 == win.y && w == win.width && h == win.height;
    if (!cov_px.reaches_region_edge || whole_window || pad > max_growth) break;
  }
  const std::vector<float>& alpha = cov_px.alpha;
  // Everything below looks within 2 px of the blob (coverage is 0 beyond the band): that box only.
  int bx0 = w, by0 = h, bx1 = 0, by1 = 0;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = cov_px.outside.data() + static_cast<std::size_t>(y) * w;
    int first = 0, last = w - 1;
    while (first < w && row[first] > 2) ++first;
    if (first == w) continue;
    while (row[last] > 2) --last;
    bx0 = std::min(bx0, first), bx1 = std::max(bx1, last + 1), by0 = std::min(by0, y), by1 = y + 1;
  }

  // (4) Moments of the coverage, over the pixels it covers, and the fit's pixels, the outline and the
  // inner ring, in one pass over the box (in its row order, which fixes the order of every sum below).
  thread_local CoveredPixels covered;
  thread_local std::vector<CoverageSample> samples;
  thread_local std::vector<internal::OutlineRay> outline, inner;
  const std::size_t box_area = static_cast<std::size_t>(std::max(0, bx1 - bx0) * std::max(0, by1 - by0));
  covered.Start(box_area);
  samples.clear(), outline.clear(), inner.clear();
  samples.reserve(box_area);
  for (int y = by0; y < by1; ++y) {
    for (int x = bx0; x < bx1; ++x) {
      const int i = y * w + x;
      const float a = alpha[i];
      const int out = cov_px.outside[i], in = cov_px.inside[i];
      if (a == 0.0f && out > 2) continue;  // neither covered nor near the edge: the box's corners
      const PixelGeometry& g = At(x0 + x, y0 + y);
      if (g.solid_angle == 0.0f) continue;
      const bool band = cov_px.band[i] != 0;
      if (a != 0.0f) covered.Add(g, a, x0 + x, y0 + y, band);
      // The fit's pixels: within 2 px of the blob's edge on either side.
      if (out <= 2 && in <= 2) samples.push_back({g.ray, g.d_du, g.d_dv, g.solid_angle, a, band, g.reach});
      if (band && a > 0.15f && a < 0.85f) outline.push_back({g.ray.cast<double>(), g.size});
      if (in == 2) inner.push_back({g.ray.cast<double>(), g.size});
    }
  }
  // The sums in scalar locals, element by element as Eigen's (which would keep them in memory across
  // the loop).
  double omega = 0.0, area = 0.0, ray0 = 0.0, ray1 = 0.0, ray2 = 0.0, px0 = 0.0, px1 = 0.0;
  for (std::size_t k = 0; k < covered.size(); ++k) {
    const double a = covered.alpha[k], wa = covered.wa[k];
    omega += wa;
    ray0 += wa * static_cast<double>(covered.plane[0][k]), ray1 += wa * static_cast<double>(covered.plane[1][k]);
    ray2 += wa * static_cast<double>(covered.plane[2][k]);
    area += a;
    px0 += a * static_cast<double>(covered.u[k]), px1 += a * static_cast<double>(covered.v[k]);
  }
  const Eigen::Vector3d sum_ray(ray0, ray1, ray2);
  const Eigen::Vector2d sum_px(px0, px1);
  det->area_px = area;
  det->radius_px = std::sqrt(std::max(0.0, area) / kPi);
  if (area > 0) det->centre_px = sum_px / area;
  if (area < o_.min_blob_px || !(omega > 0.0)) {
    det->reason = Reason::kTooSmall;
    return;
  }
  const Eigen::Vector3d axis0 = sum_ray.normalized();
  const double rho0 = std::acos(std::clamp(1.0 - omega / (2.0 * kPi), -1.0, 1.0));

  // Elongation: second moments of the coverage in the tangent plane at the mean ray (a disc: rho^2 / 4
  // along every direction; a disc swept over L: L^2 / 12 more along the sweep, the same across it).
  Eigen::Vector3d t_az, t_el;
  AzElTangents(axis0, &t_az, &t_el);
  thread_local ElongationTerms terms;
  covered.Elongation(axis0, t_az, t_el, &terms);
  double m00 = 0.0, m01 = 0.0, m11 = 0.0;
  double edge_omega2 = 0.0;  // sum of the edge pixels' squared solid angles: the seen area's noise
  for (std::size_t k = 0; k < covered.size(); ++k) {
    m00 += terms.t00[k], m01 += terms.t01[k], m11 += terms.t11[k];
    edge_omega2 += covered.omega2[k];  // + 0 off the band: the sum is never -0, so that changes nothing
  }
  Eigen::Matrix2d M;
  M << m00, m01, m01, m11;
  M /= omega;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  const double lmin = std::max(0.0, eig.eigenvalues()[0]), lmax = std::max(0.0, eig.eigenvalues()[1]);
  const double sweep = std::sqrt(12.0 * std::max(0.0, lmax - lmin));
  const Eigen::Vector3d major_E = eig.eigenvectors()(0, 1) * t_az + eig.eigenvectors()(1, 1) * t_el;

  const double pixel = camera_.PixelAngularSize(det->centre_px);
  CapFitOptions fit_options = o_.fit;
  fit_options.tolerance_rad = 0.005 * pixel;
  std::optional<CapFit> fit = FitCap(samples, axis0, rho0, fit_options);
  if (!fit) {
    det->reason = Reason::kTooSmall;
    return;
  }
  // What a whole ball's seen coverage could miss by chance: the edge pixels' noise.
  auto fractions = [&](const CapFit& f, double* inside, double* visible, double* visible_sigma) {
    const double cap = 2.0 * kPi * (1.0 - std::cos(f.rho));
    const double in = CapInsideImage(f.axis, f.rho, pixel) ? cap : PredictedInImage(f.axis, f.rho);
    *inside = std::min(1.0, in / cap);
    *visible = in > 0 ? omega / in : 0.0;
    *visible_sigma = in > 0 ? f.sigma * std::sqrt(edge_omega2) / in : 1.0;
  };
  double inside, visible, visible_sigma;
  fractions(*fit, &inside, &visible, &visible_sigma);
  double occluded_below = std::min(o_.occluded_below, 1.0 - 3.0 * visible_sigma);
  // The eye's own rotation during the exposure (the efference copy): every direction streaks by it.
  const double eye_sweep = EyeSweep(frame, axis0);
  const double smear_px = std::max(0.0, sweep - 2.0 * pixel) / (2.0 * fit->rho);  // shorter: pixelisation
  const bool eye_smeared = eye_sweep / (2.0 * fit->rho) > o_.smear_above;

  // Not a whole disc (less seen than the fitted cap, or elongated), and the eye did not sweep:
  // something may hide part of the ball. The largest circular arc of the outline then decides (a
  // streak has none that holds all of it), and the cap is fitted to the pixels along that arc alone.
  // The arc's cap may not be over 4x the seen area (below min_visible_fraction there is no
  // measurement anyway).
  // A faded tail (the coverage grew beyond the band) is a streak's, not an occluder's sharp edge.
  bool occluded = false;
  if (!eye_smeared && !cov_px.grown && inside > 0.995 && (visible < occluded_below || smear_px > 0.5 * o_.smear_above)) {
    if (inner.size() > 96) {  // a subsample suffices to keep circles from cutting the blob
      std::vector<internal::OutlineRay> thin;
      for (std::size_t k = 0; k < inner.size(); k += inner.size() / 64) thin.push_back(inner[k]);
      inner.swap(thin);
    }
    const double rho_max = std::acos(std::max(-1.0, 1.0 - std::min(2.0, 4.0 / o_.min_visible_fraction * omega / (2.0 * kPi))));
    const auto arc = internal::LargestArc(outline, inner, axis0, rho0, rho_max, 0.75);
      if (arc && arc->fraction < o_.arc_whole_fraction) {
      std::vector<CoverageSample> on_arc;
      for (const CoverageSample& px : samples) {
        // Near the arc's circle and nearest to an outline ray on it (not to the occluder's edge).
        const double d = std::atan2(arc->axis.cross(px.ray.cast<double>()).norm(), arc->axis.dot(px.ray.cast<double>()));
        if (std::abs(d - arc->rho) > 2.5 * px.reach) continue;
        const internal::OutlineRay* nearest = nullptr;
        double best = INFINITY;
        for (const auto& r : outline) {
          const double e = (r.ray - px.ray.cast<double>()).squaredNorm();
          if (e < best) best = e, nearest = &r;
        }
        if (nearest && internal::OnArc(*arc, *nearest, 0.75)) on_arc.push_back(px);
      }
      if (auto refit = FitCap(on_arc, arc->axis, arc->rho, fit_options)) {
        double in2, vis2, vs2;
        fractions(*refit, &in2, &vis2, &vs2);
        if (vis2 < visible - 0.03 && in2 > 0.995) {  // the arc explains the blob as a hidden disc
          fit = refit;
          inside = in2, visible = vis2, visible_sigma = vs2;
          occluded = true;
        }
      }
    }
  }

  det->smear = occluded ? 0.0 : std::max(smear_px, eye_sweep / (2.0 * fit->rho));
  const bool smeared = det->smear > o_.smear_above;
  det->axis_E = fit->axis;
  det->rho_rad = fit->rho;
  det->inside_fraction = inside;
  det->visible_fraction = visible;
  det->coverage_sigma = fit->sigma;
  det->fit_unit_cov = fit->unit_cov;
  det->pixel_rad = pixel;
  if (const auto uv = camera_.RayToPixel(fit->axis)) det->centre_px = *uv;

  // (5) The covariance: the fit's, with the coverage noise in excess of the render noise (texture, a
  // background edge behind the ball: errors that run along the edge rather than pixel by pixel)
  // counted over edge_correlation_px pixels at a time, and floors for the edge's common-mode error.
  const double s0 = o_.fit.prior_sigma;
  const double noise = s0 * s0 + o_.edge_correlation_px * std::max(0.0, fit->sigma * fit->sigma - s0 * s0);
  Eigen::Matrix3d cov = noise * fit->unit_cov;
  cov += Eigen::Vector3d(std::pow(o_.direction_floor_px * pixel, 2), std::pow(o_.direction_floor_px * pixel, 2),
                         std::pow(o_.radius_floor_px * pixel, 2)).asDiagonal();
  cov *= o_.covariance_scale * o_.covariance_scale;
  Eigen::Vector3d axis = fit->axis;
  double rho = fit->rho;
  // A streak too short to call smeared still misleads the sharp cap: the fitted cap grows by about
  // L / pi (a disc swept by L adds 2 rho L to its area) or, where its faint tail is missed, shrinks,
  // and the centre follows the path. L: the eye's sweep (the efference copy) or, when the coverage
  // shows a tail (the ball's own motion, which nothing else tells), the streak the moments measure.
  const double streak = cov_px.grown ? std::max(sweep, eye_sweep) : eye_sweep;
  cov(2, 2) += std::pow(0.3 * streak, 2);
  cov.topLeftCorner<2, 2>() += Eigen::Matrix2d::Identity() * std::pow(0.1 * streak, 2);

  // (6) Honest failures: none, or the covariance inflated, with the reason.
  double inflate = 1.0;
  if (inside < 0.995) {
    det->reason = Reason::kAtBorder;
    if (inside < o_.min_inside_fraction) return;
    inflate = o_.degraded_inflation;
  } else if (occluded || (visible < occluded_below && !smeared)) {
    det->reason = Reason::kOccluded;
    if (visible < o_.min_visible_fraction) return;
    // The less of the outline is seen, the less the choice of the arc can be trusted.
    inflate = o_.degraded_inflation / std::sqrt(visible);
  } else if (smeared) {
    det->reason = Reason::kSmeared;
    if (det->smear > o_.max_smear) return;
    // A streak: its centroid (the moments) is the ball at mid-exposure, and its width across the
    // sweep is the ball's (a swept disc keeps rho^2 / 4 across it). Neither the ball's speed nor its
    // path over the exposure is known: sigma = a quarter of the streak along it (without the
    // efference copy the measurement is also stamped at the frame's instant, half a streak away),
    // and a tenth of rho.
    axis = axis0;
    rho = std::max(0.5 * rho0, 2.0 * std::sqrt(lmin));
    const double length = std::max(sweep, eye_sweep) * (frame.X_WE_open ? 0.25 : 0.5);
    Eigen::Vector3d ta, te;
    AzElTangents(axis, &ta, &te);
    const Eigen::Vector2d u(major_E.dot(ta), major_E.dot(te));
    cov.topLeftCorner<2, 2>() += length * length * u * u.transpose() / std::max(1e-12, u.squaredNorm());
    cov(2, 2) += std::pow(0.1 * rho, 2);
    inflate = o_.degraded_inflation;
  }
  cov *= inflate * inflate;
  det->measurement = ToMeasurement(axis, rho, cov, frame);
}

double BallDetector::Impl::EyeSweep(const FrameInfo& frame, const Eigen::Vector3d& axis) const {
  if (!frame.X_WE_open) return 0.0;
  const Eigen::AngleAxisd turn(Eigen::Quaterniond(frame.X_WE.linear()).inverse() *
                               Eigen::Quaterniond(frame.X_WE_open->linear()));
  return turn.angle() * turn.axis().cross(axis).norm();
}

BallMeasurement BallDetector::Impl::ToMeasurement(const Eigen::Vector3d& axis, double rho, const Eigen::Matrix3d& cov,
                                                  const FrameInfo& frame) const {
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
  if (radius_rel_sigma_ > 0) m.R(2, 2) += std::pow(radius_rel_sigma_ * range, 2);
  if (neural_) m = neural_->Apply(m, frame.frame_index);
  return m;
}

BallDetector::BallDetector(const CameraModel& camera, const DetectorOptions& options)
    : impl_(std::make_unique<Impl>(camera, options)) {}
BallDetector::~BallDetector() = default;
BallDetector::BallDetector(BallDetector&&) noexcept = default;

Detection BallDetector::Detect(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                               const std::optional<Gate>& gate) const {
  return impl_->Detect(rgb, frame, gate);
}
const CameraModel& BallDetector::camera() const { return impl_->camera_; }
const DetectorOptions& BallDetector::options() const { return impl_->o_; }

}  // namespace eyecatch::perception
