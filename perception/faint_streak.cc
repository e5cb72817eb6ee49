// A faint streak (Detect's last resort on a clean image with an exposure, DetectorOptions::
// faint_streaks). A ball swept over more than about two of its diameters covers each pixel of its path
// for less than half the exposure, so no pixel keeps the ball's chromaticity and the colour test finds
// nothing, though the streak is plain to see. Each pixel's linear colour p is unmixed instead against
// the local background g (the median of a box several ball widths wide, which a thin streak does not
// move) into the ball's colour direction c,
//   p = a c + beta g  (least squares),   alpha = 1 - beta,
// counted where the mix explains the pixel (a residual small beside p - g) and the ball's radiance
// a / alpha is a fair share of the background's (a texture a little darker than its median unmixes as
// a dim ball; against a bright sky a fixed radiance suffices). The streak is where the 3 x 3 mean of
// that coverage stands clear of zero and the pixel stands out from the medians on every side (a
// region's edge matches its own region on three). The candidates, nearest the gate's prediction
// first (ungated: the visual axis), are measured by the swept cap (perception/swept_cap_fit.h) fitted
// to every pixel within a ball's width of the blob; the first that is whole (its ring clear, its
// streak on the pixels) is the measurement, with the fit's covariance, its floors and what the model
// misses (shares of the streak along it and of rho), inflated by degraded_inflation, reason `smeared`.
// Ungated, the median's box runs over three scales from the widest, a measurement kept only by a box
// wide enough for the ball it measured.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/units.h"
#include "perception/internal/detector_impl.h"
#include "perception/swept_cap_fit.h"

namespace eyecatch::perception {
namespace {

// p = a c + beta g by least squares: alpha = 1 - beta where the ball's radiance a / alpha is above
// min_contrast |g| or min_radiance and the residual is under `residual_share` of |p - g| (and the
// 8-bit code's step); false where c and g are nearly parallel.
bool Unmix(const Eigen::Vector3f& p, const Eigen::Vector3f& g, const Eigen::Vector3f& c, float residual_share,
           float min_contrast, float min_radiance, float* alpha) {
  const float ncc = c.dot(c), ncg = c.dot(g), ngg = g.dot(g);
  const float det = ncc * ngg - ncg * ncg;
  if (!(det > 1e-3f * ncc * ngg)) return false;
  const float bc = c.dot(p), bg = g.dot(p);
  const float a = (ngg * bc - ncg * bg) / det, beta = (ncc * bg - ncg * bc) / det;
  // The ball's radiance a / alpha beside the background's: a texture a little darker or more
  // saturated than its surround's median also unmixes as a share of the ball, but a dim one.
  const float a_min = (1.0f - beta) * std::min(min_contrast * g.norm(), min_radiance);
  if (!(a > a_min) || !(beta < 1.0f)) return false;
  const float residual = (p - a * c - beta * g).norm();
  constexpr float kStep = 2.0f / 255.0f;  // a few codes of the 8-bit image, in linear units
  if (!(residual <= residual_share * (p - g).norm() + kStep * (1.0f + g.norm()))) return false;
  *alpha = 1.0f - beta;
  return true;
}

// The mean coverage over the ring's pixels beyond `near` (masks from (rx0, ry0); alpha, mixed over
// the window w) that the camera sees; 0 without any.
double RingCoverage(const cv::Mat& ring, const cv::Mat& near, int rx0, int ry0, const internal::Window& w,
                    const std::vector<float>& alpha, const std::vector<std::uint8_t>& mixed,
                    const std::vector<internal::PixelGeometry>& px, int W) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < ring.rows; ++y) {
    for (int x = 0; x < ring.cols; ++x) {
      if (!ring.at<std::uint8_t>(y, x) || near.at<std::uint8_t>(y, x)) continue;
      const int ix = rx0 + x, iy = ry0 + y;
      if (px[static_cast<std::size_t>(iy) * W + ix].solid_angle == 0.0f) continue;
      const std::size_t i = static_cast<std::size_t>(iy - w.y) * w.width + (ix - w.x);
      sum += mixed[i] ? std::clamp(alpha[i], 0.0f, 1.0f) : 0.0f;
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

// The median over the (2 half + 1)^2 box around each pixel. Beyond 7 px the image is first averaged
// over f x f blocks (f = half / 7) and the median taken over 15 x 15 of them: the same box, a fraction
// of the work (a thin streak stays a minority of the blocks as of the pixels).
void LocalMedian(const cv::Mat& image, int half, cv::Mat* median) {
  constexpr int kBase = 7;
  const int f = std::max(1, half / kBase);
  if (f == 1) {
    cv::medianBlur(image, *median, 2 * half + 1);
    return;
  }
  thread_local cv::Mat small, small_median;
  const cv::Size size((image.cols + f - 1) / f, (image.rows + f - 1) / f);
  cv::resize(image, small, size, 0, 0, cv::INTER_AREA);
  cv::medianBlur(small, small_median, 2 * kBase + 1);
  cv::resize(small_median, *median, image.size(), 0, 0, cv::INTER_LINEAR);
}

// The point of the blob's box nearest to uv: a streak reaches back from where the gate predicts the
// ball at the shutter's close by its length, so its centroid (mid-exposure) lies half a streak off.
Eigen::Vector2d NearestInBox(const internal::Blob& b, const Eigen::Vector2d& uv) {
  return {std::clamp(uv.x(), static_cast<double>(b.x0), static_cast<double>(b.x1 - 1)),
          std::clamp(uv.y(), static_cast<double>(b.y0), static_cast<double>(b.y1 - 1))};
}

}  // namespace

Detection BallDetector::Impl::DetectFaintStreak(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                                                const std::optional<Gate>& gate) const {
  // The background's median over a box of 2 half + 1 pixels a side, at least faint_box_radii ball
  // radii across the path (wider and the box's own colours mix into it, narrower and the ball is the
  // median): the gate's predicted ball says which; ungated, the scales from the widest, each
  // measurement kept only by a scale that wide for the ball it measured.
  const int gated_half =
      gate ? std::clamp(static_cast<int>(std::ceil(o_.faint_box_radii * gate->radius_px)), 7, 31) : 0;
  const std::vector<int> halves = gate ? std::vector<int>{gated_half} : std::vector<int>{31, 15, 7};
  std::optional<Detection> failed;
  for (const int half : halves) {
    Detection det = FaintStreakAt(rgb, frame, gate, half);
    const bool fits = gate || o_.faint_box_radii * det.rho_rad <= half * det.pixel_rad;
    if (det.measurement && fits) return det;
    if (!failed) failed = std::move(det);
  }
  failed->measurement.reset(), failed->image_measurement.reset();
  if (failed->reason == Reason::kNone) failed->reason = Reason::kSmeared;
  return *failed;
}

Detection BallDetector::Impl::FaintStreakAt(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                                            const std::optional<Gate>& gate, int half) const {
  Detection det;
  det.reason = Reason::kNoBlob;
  // Gated, the window grows by the median's box: a streak reaches back from the predicted ball by its
  // length, and the median needs background around it.
  Window w = Window{0, 0, W_, H_};
  if (gate) {
    const Window g = GateWindow(*gate);
    if (g.area() == 0) return det;
    const int x0 = std::max(0, g.x - half), y0 = std::max(0, g.y - half);
    w = {x0, y0, std::min(W_, g.x + g.width + half) - x0, std::min(H_, g.y + g.height + half) - y0};
  }
  thread_local cv::Mat crop, median;
  cv::Mat(H_, W_, CV_8UC3, const_cast<std::uint8_t*>(rgb.row(0)), static_cast<std::size_t>(rgb.row(1) - rgb.row(0)))(
      cv::Rect(w.x, w.y, w.width, w.height))
      .copyTo(crop);
  LocalMedian(crop, half, &median);
  thread_local std::vector<float> alpha;
  thread_local std::vector<std::uint8_t> mixed;
  thread_local cv::Mat evidence, mean;
  FaintCoverageMap(crop, median, w, half, &alpha, &mixed, &evidence);
  const std::size_t n = static_cast<std::size_t>(w.area());
  cv::blur(evidence, mean, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_CONSTANT);
  thread_local std::vector<std::uint8_t> mask;
  mask.assign(n, 0);
  int x0 = w.width, y0 = w.height, x1 = 0, y1 = 0;
  const float seed = static_cast<float>(o_.faint_seed_coverage);
  for (int y = 0; y < w.height; ++y) {
    const float* m = mean.ptr<float>(y);
    for (int x = 0; x < w.width; ++x) {
      if (!(m[x] >= seed)) continue;
      mask[static_cast<std::size_t>(y) * w.width + x] = 255;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
    }
  }
  const Window set = x1 > x0 ? Window{x0, y0, x1 - x0, y1 - y0} : Window{0, 0, 0, 0};
  const Components comps = Label(internal::ClassifiedWindow{w, mask.data(), set});
  det.blobs = static_cast<int>(comps.blobs.size());
  return FirstFaintCandidate(comps, alpha, mixed, frame, gate, std::move(det));
}

void BallDetector::Impl::FaintCoverageMap(const cv::Mat& crop, const cv::Mat& median, const Window& w, int half,
                                          std::vector<float>* alpha, std::vector<std::uint8_t>* mixed,
                                          cv::Mat* evidence) const {
  const auto& lin = chroma_.linear_table();
  const Eigen::Vector3f& c = chroma_.ball_direction();
  const std::size_t n = static_cast<std::size_t>(w.area());
  alpha->assign(n, 0.0f), mixed->assign(n, 0);
  evidence->create(w.height, w.width, CV_32F);
  const float residual_share = static_cast<float>(o_.faint_residual_share);
  const float min_contrast = static_cast<float>(o_.faint_min_contrast);
  const float min_radiance = static_cast<float>(o_.faint_min_radiance);
  // A ball's streak, a line, stands out from the background on every side; a pixel of a region's
  // edge (a wall's top against the sky, whose median there is the sky's) matches the region's own
  // median on the three sides facing into it. The sides: the medians half a box away in the eight
  // directions (within the window and on pixels the camera sees).
  const auto StandsOut = [&](const Eigen::Vector3f& p, int x, int y) {
    int against = 0;
    for (int k = 0; k < 8; ++k) {
      static constexpr int kDir[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
      const int sx = x + kDir[k][0] * half, sy = y + kDir[k][1] * half;
      if (sx < 0 || sy < 0 || sx >= w.width || sy >= w.height || At(w.x + sx, w.y + sy).solid_angle == 0.0f) continue;
      const std::uint8_t* s8 = median.ptr<std::uint8_t>(sy) + 3 * sx;
      const Eigen::Vector3f side(lin[s8[0]], lin[s8[1]], lin[s8[2]]);
      float side_alpha = 0.0f;
      if (!Unmix(p, side, c, residual_share, min_contrast, min_radiance, &side_alpha)) ++against;
    }
    return against <= o_.faint_sides_against;
  };
  for (int y = 0; y < w.height; ++y) {
    const std::uint8_t *p8 = crop.ptr<std::uint8_t>(y), *g8 = median.ptr<std::uint8_t>(y);
    float* e = evidence->ptr<float>(y);
    for (int x = 0; x < w.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w.width + x;
      e[x] = 0.0f;
      if (At(w.x + x, w.y + y).solid_angle == 0.0f) continue;
      const Eigen::Vector3f p(lin[p8[3 * x]], lin[p8[3 * x + 1]], lin[p8[3 * x + 2]]);
      const Eigen::Vector3f g(lin[g8[3 * x]], lin[g8[3 * x + 1]], lin[g8[3 * x + 2]]);
      float a = 0.0f;
      if (!Unmix(p, g, c, residual_share, min_contrast, min_radiance, &a)) continue;
      (*alpha)[i] = a, (*mixed)[i] = 1;
      if (StandsOut(p, x, y)) e[x] = std::clamp(a, 0.0f, 1.0f);
    }
  }
}

Detection BallDetector::Impl::FirstFaintCandidate(const Components& comps, const std::vector<float>& alpha,
                                                  const std::vector<std::uint8_t>& mixed, const FrameInfo& frame,
                                                  const std::optional<Gate>& gate, Detection det) const {
  // Another colour's edge against a bright surround also unmixes as a faint share of the ball: the
  // candidates in the order ChooseBlob prefers them, the first that measures as a swept disc taken.
  std::vector<const Blob*> order;
  for (const Blob& b : comps.blobs) order.push_back(&b);
  const auto rank = [&](const Blob* b) {
    if (gate) return gate->Distance2(NearestInBox(*b, gate->uv));
    const Eigen::Vector2d uv = b->centroid.array().round().matrix();
    const double cos_ecc = At(static_cast<int>(uv.x()), static_cast<int>(uv.y())).ray.x();
    const double ecc = std::acos(std::clamp(cos_ecc, -1.0, 1.0));
    return b->pixels >= o_.choice_min_px ? ecc : ecc + 10.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](const Blob* a, const Blob* b) { return rank(a) < rank(b); });
  const std::size_t most = static_cast<std::size_t>(o_.faint_max_candidates);
  if (order.size() > most) order.resize(most);
  for (const Blob* b : order) {
    Detection candidate = det;
    candidate.gated = gate.has_value();
    candidate.centre_px = b->centroid;
    candidate.gate_distance = gate ? std::sqrt(gate->Distance2(NearestInBox(*b, gate->uv))) : 0.0;
    if (gate && candidate.gate_distance > o_.gate_sigmas) break;  // the rest are further still
    MeasureFaintStreak(comps, *b, alpha, mixed, frame, &candidate);
    if (candidate.measurement) return candidate;
    if (b == order.front()) det = candidate;  // the preferred one's failure, when none measures
  }
  return det;
}

void BallDetector::Impl::MeasureFaintStreak(const Components& comps, const Blob& blob, const std::vector<float>& alpha,
                                            const std::vector<std::uint8_t>& mixed, const FrameInfo& frame,
                                            Detection* det) const {
  const Window& w = comps.window;
  // Every pixel within a ball's width of the blob (the streak's faint ends and edges, where the 3 x 3
  // mean fell under the seed), found by dilating the blob.
  const double width_px = std::max(2.0, 0.5 * std::min(blob.x1 - blob.x0, blob.y1 - blob.y0));
  const int d = std::min(12, static_cast<int>(std::ceil(width_px)));
  // and the ring kRing pixels beyond that, which a whole streak leaves uncovered.
  constexpr int kRing = 4;
  const int m = d + kRing;
  const int rx0 = std::max(w.x, blob.x0 - m), ry0 = std::max(w.y, blob.y0 - m);
  const int rx1 = std::min(w.x + w.width, blob.x1 + m), ry1 = std::min(w.y + w.height, blob.y1 + m);
  cv::Mat in_blob = cv::Mat::zeros(ry1 - ry0, rx1 - rx0, CV_8U), near, ring;
  const Window& lw = comps.labelled;
  for (int y = std::max(ry0, lw.y); y < std::min(ry1, lw.y + lw.height); ++y) {
    const int* row = comps.labels.ptr<int>(y - lw.y);
    for (int x = std::max(rx0, lw.x); x < std::min(rx1, lw.x + lw.width); ++x) {
      if (row[x - lw.x] == blob.label) in_blob.at<std::uint8_t>(y - ry0, x - rx0) = 1;
    }
  }
  cv::dilate(in_blob, near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * d + 1, 2 * d + 1)));
  cv::dilate(in_blob, ring, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * m + 1, 2 * m + 1)));
  // A fragment of something larger (a near ball's wide smear, whose middle is its own median at this
  // scale) has more of it around.
  if (RingCoverage(ring, near, rx0, ry0, w, alpha, mixed, px_, W_) > o_.faint_ring_coverage) {
    det->reason = Reason::kSmeared;
    return;
  }
  // The moments (the fit's start) from the pixels the mix explains; the fit sees every pixel of the
  // region, those it does not explain as uncovered (a pixel of the path that the ball missed in every
  // one of its samples).
  thread_local internal::CoveredPixels covered;
  thread_local std::vector<CoverageSample> samples;
  covered.Start(static_cast<std::size_t>(near.total()));
  samples.clear();
  for (int y = ry0; y < ry1; ++y) {
    for (int x = rx0; x < rx1; ++x) {
      if (!near.at<std::uint8_t>(y - ry0, x - rx0)) continue;
      const PixelGeometry& g = At(x, y);
      // The streak runs off the image (or onto the pixels the camera does not see): a part is missing.
      if (g.solid_angle == 0.0f || x == 0 || y == 0 || x == W_ - 1 || y == H_ - 1) {
        det->reason = Reason::kAtBorder;
        return;
      }
      const std::size_t i = static_cast<std::size_t>(y - w.y) * w.width + (x - w.x);
      const float a = mixed[i] ? std::clamp(alpha[i], -0.5f, 1.5f) : 0.0f;
      samples.push_back({g.ray, g.d_du, g.d_dv, g.solid_angle, a, true, g.reach});
      if (mixed[i]) covered.Add(g, a, x, y, true);
    }
  }
  FitFaintStreak(covered, samples, frame, det);
}

void BallDetector::Impl::FitFaintStreak(const internal::CoveredPixels& covered, std::span<const CoverageSample> samples,
                                        const FrameInfo& frame, Detection* det) const {
  const internal::CleanMoments moments = internal::CoverageMoments(covered);
  if (!SeenEnough(moments, det)) return;
  thread_local internal::ElongationTerms terms;
  const internal::CleanElongation e = internal::CoverageElongation(covered, moments.axis0, moments.omega, &terms);
  const double pixel = camera_.PixelAngularSize(det->centre_px);
  Eigen::Vector3d ta, te;
  AzElTangents(moments.axis0, &ta, &te);
  SweptCapOptions options;
  options.fit = FitOptions(pixel);
  options.spacing_rad = o_.streak_spacing_px * pixel;
  options.max_positions = o_.streak_max_positions;
  const Eigen::Vector2d s0 = e.sweep * Eigen::Vector2d(e.major_E.dot(ta), e.major_E.dot(te));
  const double rho0 = std::max(0.5 * pixel, std::min(moments.rho0, 2.0 * std::sqrt(e.lmin)));
  const auto fit = FitSweptCap(samples, moments.axis0, rho0, s0, options);
  det->reason = Reason::kSmeared;
  if (!fit || !(fit->rho > 0.0)) return;
  const double L = fit->streak.norm();
  det->axis_E = fit->axis;
  det->rho_rad = fit->rho;
  det->smear = L / (2.0 * fit->rho);
  det->pixel_rad = pixel;
  det->inside_fraction = fit->inside_fraction;
  det->visible_fraction = 1.0;
  det->coverage_sigma = fit->sigma;
  // A streak that runs beyond the region's pixels, or too long to say where the ball was.
  if (!(fit->inside_fraction >= o_.streak_inside_fraction) || det->smear > o_.faint_max_smear) return;
  FaintVerdict(*fit, pixel, frame, det);
}

void BallDetector::Impl::FaintVerdict(const SweptCapFit& fit, double pixel, const FrameInfo& frame,
                                      Detection* det) const {
  // The fit's covariance, its floors, and what the model misses (the path's curve and the speed's
  // change over the exposure, the shading): a share of the streak along it and of rho every way.
  Eigen::Matrix3d cov = fit.cov.topLeftCorner<3, 3>();
  cov += Eigen::Vector3d(std::pow(o_.direction_floor_px * pixel, 2), std::pow(o_.direction_floor_px * pixel, 2),
                         std::pow(o_.radius_floor_px * pixel, 2)).asDiagonal();
  const double miss = o_.streak_radius_share * fit.rho;
  cov += Eigen::Matrix3d::Identity() * miss * miss;
  cov.topLeftCorner<2, 2>() += std::pow(o_.streak_length_share, 2) * fit.streak * fit.streak.transpose();
  cov *= std::pow(o_.degraded_inflation, 2);
  if (const auto uv = camera_.RayToPixel(fit.axis)) det->centre_px = *uv;
  SetMeasurement(fit.axis, fit.rho, cov, frame, det);
}

}  // namespace eyecatch::perception
