#pragma once
// The detector's private state and steps, shared by its implementation files: ball_detector.cc (the
// search and the choice of blob), clean_measure.cc (the measurement of a clean image, steps 3-6 of
// ball_detector.h), pooled_measure.cc (the measurement when the observer's own sensor is too noisy for
// one pixel to tell ball from background) and cap_in_image.cc (how much of a cap the image holds).

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include "perception/ball_detector.h"
#include "perception/cap_fit.h"
#include "perception/swept_cap_fit.h"
#include "perception/internal/arc_search.h"
#include "perception/internal/binned_camera.h"
#include "perception/internal/chroma_classifier.h"
#include "perception/internal/edge_coverage.h"

namespace eyecatch::perception {
namespace internal {

// What the detector knows of each pixel from the camera model alone.
struct PixelGeometry {
  Eigen::Vector3f ray = Eigen::Vector3f::UnitX();  // unit centre ray
  Eigen::Vector3f d_du = Eigen::Vector3f::Zero();  // d ray / d u (rad per pixel)
  Eigen::Vector3f d_dv = Eigen::Vector3f::Zero();
  float solid_angle = 0.0f;                        // 0: the pixel sees nothing valid
  float size = 0.0f;                               // largest angular step (rad)
  float reach = 0.0f;                              // |d_du| + |d_dv|
};

struct Blob {
  int label = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // image coordinates, [x0, x1) x [y0, y1)
  int pixels = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double evidence = 0.0;  // the matched search's (matched_search.cc): its strongest disc's chi-square; else 0
};

// A window already classified ball-coloured (255) or not (0), and the box of its ball-coloured pixels
// (window coordinates; empty: none).
struct ClassifiedWindow {
  Window window;
  const std::uint8_t* mask = nullptr;  // window-sized, row by row
  Window set;
};

struct Components {
  Window window;
  Window labelled;  // the box (image coordinates) holding the window's ball-coloured pixels
  cv::Mat labels;   // labelled-sized, CV_32S; 0 = not ball-coloured (valid until the next Label)
  std::vector<Blob> blobs;
};

// Each covered pixel's share of the second moments in the tangent plane at the mean ray (clean_measure.cc).
struct ElongationTerms {
  std::vector<double> t00, t01, t11;
};

// The pixels the coverage covers, as planes for the elongation kernel: sized for the box up front and
// written by index (a push_back per plane and pixel would check fifteen capacities each time).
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
  // Each pixel's terms of the second moments about `axis` in the plane (t_az, t_el) at it.
  void Elongation(const Eigen::Vector3d& axis, const Eigen::Vector3d& t_az, const Eigen::Vector3d& t_el,
                  ElongationTerms* t) const;
};

// The clean measurement's pixels around the chosen blob (clean_measure.cc), from one step to the next;
// kept per thread across detections (a detection measures a few hundred pixels: allocating for them
// would cost a tenth of it).
struct CleanPass {
  // Step 3: the region of interest at (x0, y0), w x h (image coordinates), the chosen blob's and the
  // other blobs' masks over it, and the coverage there.
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<std::uint8_t> in_blob, other;
  EdgeCoverage coverage;
  // The box of the band: the region's pixels within 2 px of the blob, [bx0, bx1) x [by0, by1) in
  // region coordinates (empty: bx0 >= bx1).
  int bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;
  // Step 4, from one pass over the box in its row order (which fixes the order of every sum): the
  // covered pixels, the fit's pixels (within 2 px of the edge either side), the outline (edge-band
  // pixels of partial coverage) and the inner ring (2 px inside the edge).
  CoveredPixels covered;
  std::vector<CoverageSample> samples;
  std::vector<OutlineRay> outline, inner;
  ElongationTerms terms;
  // With an exposure: the swept-cap fit's pixels, every pixel within 2 px outside the edge and all
  // inside it, each with its unmixed coverage (EdgeCoverage::swept_alpha).
  std::vector<CoverageSample> swept_samples;
};

// The coverage's moments (step 4): the seen solid angle and area, the centroid's sums, and the first
// cap (the mean ray; rho from the solid angle, Omega = 2 pi (1 - cos rho)).
struct CleanMoments {
  double omega = 0.0;                           // sum of alpha Omega (sr)
  double area = 0.0;                            // sum of alpha (pixels)
  Eigen::Vector2d sum_px = Eigen::Vector2d::Zero();  // sum of alpha (u, v)
  Eigen::Vector3d axis0 = Eigen::Vector3d::UnitX();
  double rho0 = 0.0;
};

// The coverage's elongation about the mean ray (step 4): the second moments' eigenvalues in the
// tangent plane (rad^2), the streak length they show, sqrt(12 (lmax - lmin)), along major_E, and the
// sum of the edge pixels' squared solid angles (the seen area's noise).
struct CleanElongation {
  double lmin = 0.0, lmax = 0.0, sweep = 0.0;
  Eigen::Vector3d major_E = Eigen::Vector3d::UnitY();
  Eigen::Vector2d anisotropy = Eigen::Vector2d::Zero();  // (m00 - m11, 2 m01) (retinal_motion.cc)
  double edge_omega2 = 0.0;
};

// The coverage's moments over the pixels it covers, and its elongation about their mean ray
// (clean_measure.cc; faint_streak.cc measures a faint streak by them).
CleanMoments CoverageMoments(const CoveredPixels& covered);
CleanElongation CoverageElongation(const CoveredPixels& covered, const Eigen::Vector3d& axis0, double omega,
                                   ElongationTerms* terms);

// How much of a fitted cap the image holds (inside) and, of that, how much is seen (visible), with
// what a whole ball's seen fraction could miss by chance (visible_sigma).
struct SeenFractions {
  double inside = 0.0, visible = 0.0, visible_sigma = 0.0;
};

// The cap the clean measurement settles on: the fit to the whole blob, or to its largest arc when that
// explains the blob as a hidden disc (occluded).
struct CleanCap {
  CapFit fit;
  SeenFractions seen;
  bool occluded = false;
};

// The pooled measurement's pixels around a cap (pooled_measure.cc): each one's coverage, debiased
// colour, per-channel variance and coverage variance, and the background's mean colours.
// G is the whole ring's mean, bg each pixel's background: the mean of the ring's sector it lies in
// (the background around a ball is seldom one colour: sky above a horizon, a wall beside the ground).
struct PooledPass {
  std::vector<CoverageSample> samples;
  std::vector<Eigen::Vector3d> colour, var, bg;
  std::vector<double> var_alpha;
  std::vector<int> sector;  // of each fit pixel: its sector of the ring around the cap
  // Of each fit pixel, the colour its box of box_pixels says (the pooled mean, clamping undone).
  std::vector<Eigen::Vector3d> box;
  int box_pixels = 1;
  Eigen::Vector3d G = Eigen::Vector3d::Zero();
  int ring = 0;
};

// The pooled cap after the occlusion check (pooled_occlusion.cc): the fit to the whole pass, or, when
// a stretch of its outline is hidden (occluded), to the rest, with the share of the cap seen.
struct PooledCap {
  CapFit fit;
  double visible = 1.0;
  bool occluded = false;
};

// The streak a pooled blob shows (pooled_measure.cc): its length (rad) and long axis in the
// azimuth-elevation tangent plane at its mean ray; 0 for a disc.
struct PooledStreak {
  double length = 0.0;
  Eigen::Vector2d major = Eigen::Vector2d::UnitX();
  // CoverageStreak's: the moments' anisotropy (m00 - m11, 2 m01) and the sigma of each component.
  Eigen::Vector2d anisotropy = Eigen::Vector2d::Zero();
  double anisotropy_sigma = 0.0;
};

// The sigma of each component of the clean coverage's anisotropy about `axis` (retinal_motion.cc):
// the edge band's coverage noise sigma_alpha through each pixel's weight in it.
double CleanAnisotropySigma(const CoveredPixels& covered, const Eigen::Vector3d& axis, double omega, double sigma_alpha);

// The streak the unmixed coverages of a pass show around its fitted cap (pooled_streak.cc).
PooledStreak CoverageStreak(const PooledPass& pass, const CapFit& fit);

// Where a search looks for the ball: the window, widened to the whole image when it holds nothing of
// the ball's colour or cuts the chosen blob (so the reason tells no_blob from outside_gate), or the
// window only (a pooled or a binned image: see BallDetector::Impl::Detect).
enum class Search { kWidenToImage, kWindowOnly };

}  // namespace internal

class BallDetector::Impl {
 public:
  Impl(const CameraModel& camera, const DetectorOptions& options);
  ~Impl();
  Detection Detect(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame, const std::optional<Gate>& gate) const;
  // The gate's ellipse at gate_sigmas, plus the ball's radius and a margin for the edge band.
  internal::Window GateWindow(const Gate& gate) const;

  const CameraModel& camera_;
  const DetectorOptions o_;

 private:
  using Blob = internal::Blob;
  using Components = internal::Components;
  using PixelGeometry = internal::PixelGeometry;
  using Window = internal::Window;

  // One search and measurement, pooled over (2k + 1)^2 pixels (k = 0: per pixel).
  // `classified`: the gate's window, classified already (a binned one: BinWindow).
  Detection DetectAt(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame, const std::optional<Gate>& gate,
                     int k, internal::Search search, const internal::ClassifiedWindow* classified = nullptr,
                     int matched_r = 0) const;
  // The blob DetectAt measures: nearest the gate's prediction, or ungated the most evidence (pooled) or
  // the one nearest the visual axis; its gate distance (0 ungated) into *gate_distance.
  const Blob* ChooseBlob(const Components& c, const std::optional<Gate>& gate, int k, double* gate_distance) const;
  // Whether the window (not the image's edge) cuts the blob, within a margin for its edge band.
  bool CutByWindow(const Blob& b, const Window& w) const;
  // The binning a ball of this radius asks for (1: none; DetectorOptions::binned_radius_px), and
  // whether a binned detection measured a clean ball at that scale (DetectorOptions::binned_max_smear).
  int Binning(double radius_px) const;
  bool AtBinnedScale(const Detection& det, int s, const FrameInfo& frame) const;
  // The search and measurement on the image binned s x s around the gate, in this image's pixels.
  Detection DetectBinned(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame, const Gate& gate, int s) const;
  // The detector of the image binned s x s (below), made on first use (thread-safe).
  struct Binned;
  const Binned& BinnedAt(int s) const;
  // The window w of the image binned by `level` into *binned (its image's size; only w written):
  // false when the window holds nothing ball-coloured.
  // *classified: the window's classification by the binned level's colours.
  bool BinWindow(const ImageView<const std::uint8_t>& rgb, const Binned& level, const Window& w,
                 std::vector<std::uint8_t>* binned, internal::ClassifiedWindow* classified) const;
  // The ball-coloured components of the window by `chroma`, or of a window classified already.
  Components Label(const ImageView<const std::uint8_t>& rgb, const Window& window,
                   const internal::ChromaClassifier& chroma) const;
  Components Label(const internal::ClassifiedWindow& classified) const;
  // With a noisy sensor: the same on the image box-filtered over (2k + 1)^2 pixels, with the
  // tolerance widened by what is left of the noise there.
  Components LabelPooled(const ImageView<const std::uint8_t>& rgb, const Window& window, int k) const;
  // matched_search.cc: the pixels where the ball's evidence summed over (2r + 1)^2 pixels against
  // the local background stands above DetectorOptions::matched_z, labelled.
  Components LabelMatched(const ImageView<const std::uint8_t>& rgb, const Window& window, int r) const;
  // The window's linear colours (0 where the camera sees nothing) and their mean over the valid
  // pixels of each (2k + 1)^2 box.
  void PoolWindow(const ImageView<const std::uint8_t>& rgb, const Window& w, int k, cv::Mat* raw, cv::Mat* pooled) const;
  // How far to pool for a gate (or none): the noise's need, capped by the ball's predicted size.
  int PoolingRadius(const std::optional<Gate>& gate) const;
  // clean_measure.cc: the measurement of a clean image (steps 3-6), in the order of the calls.
  void Measure(const ImageView<const std::uint8_t>& rgb, const Components& comps, const Blob& blob,
               const FrameInfo& frame, Detection* det) const;
  // The seen coverage's area and centre into *det; false (too_small) when it is under min_blob_px.
  bool SeenEnough(const internal::CleanMoments& moments, Detection* det) const;
  // (3) The region of interest around the blob, widened while a streak's tail reaches its edge, and
  // the coverage over it.
  void MeasureRegion(const ImageView<const std::uint8_t>& rgb, const Components& comps, const Blob& blob,
                     const FrameInfo& frame, internal::CleanPass* pass) const;
  // (4) The pixels of the band's box: covered, the fit's, the outline and the inner ring.
  void CollectPixels(internal::CleanPass* pass) const;
  // The fitted cap's inside and seen fractions, given the seen solid angle and its edge noise.
  internal::SeenFractions Fractions(const CapFit& fit, double omega, double edge_omega2, double pixel) const;
  // (6) The occlusion check: the cap refitted to the largest circular arc of the outline, taken (into
  // *cap, occluded) when it explains the blob as a hidden disc.
  void RefitToLargestArc(const internal::CleanMoments& moments, double edge_omega2, const CapFitOptions& fit_options,
                         double pixel, internal::CleanPass* pass, internal::CleanCap* cap) const;
  // (5) The covariance of (t_az, t_el, rho) from the fit, its floors and a sweep of `streak` rad.
  Eigen::Matrix3d CleanCovariance(const CapFit& fit, double pixel, double streak) const;
  // (6) The honest-failure verdict: the reason, and the measurement with the covariance inflated, or none.
  void CleanVerdict(const internal::CleanMoments& moments, const internal::CleanElongation& elongation,
                    const internal::CleanCap& cap, double occluded_below, double eye_sweep, const FrameInfo& frame,
                    Eigen::Matrix3d cov, Detection* det) const;
  // faint_streak.cc: with an exposure, a streak whose every pixel is too mixed with the background for
  // the colour test (a ball swept over more than about two diameters), found and measured by its
  // pixels' coverage unmixed against the local background; searched in the gate's window or, ungated,
  // the whole image.
  Detection DetectFaintStreak(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame,
                              const std::optional<Gate>& gate) const;
  // The search with the background's median over (2 half + 1)^2 pixels.
  Detection FaintStreakAt(const ImageView<const std::uint8_t>& rgb, const FrameInfo& frame, const std::optional<Gate>& gate,
                          int half) const;
  // Each window pixel's unmixing against the median (alpha where it explains the pixel: mixed), and
  // the coverage of those that stand out from every side (evidence).
  void FaintCoverageMap(const cv::Mat& crop, const cv::Mat& median, const Window& w, int half, std::vector<float>* alpha,
                        std::vector<std::uint8_t>* mixed, cv::Mat* evidence) const;
  // The blobs in ChooseBlob's order, each measured until one is (else the first one's failure, or det).
  Detection FirstFaintCandidate(const Components& comps, const std::vector<float>& alpha,
                                const std::vector<std::uint8_t>& mixed, const FrameInfo& frame,
                                const std::optional<Gate>& gate, Detection det) const;
  // The chosen faint blob measured by its coverage's moments (alpha, mixed: the window's unmixing).
  void MeasureFaintStreak(const Components& comps, const Blob& blob, const std::vector<float>& alpha,
                          const std::vector<std::uint8_t>& mixed, const FrameInfo& frame, Detection* det) const;
  // The swept cap fitted to the region's coverage (samples) from the moments of the pixels the mix
  // explains (covered), and its verdict.
  void FitFaintStreak(const internal::CoveredPixels& covered, std::span<const CoverageSample> samples,
                      const FrameInfo& frame, Detection* det) const;
  // The faint streak's measurement from its swept cap: the fit's covariance, its floors and what the
  // model misses, inflated; reason smeared.
  void FaintVerdict(const SweptCapFit& fit, double pixel, const FrameInfo& frame, Detection* det) const;
  // pooled_measure.cc: the cap fitted to every pixel's coverage, unmixed from the raw (noisy) pixels
  // between the ball's and the background's mean colours, with the noise the sensor model predicts.
  void MeasurePooled(const ImageView<const std::uint8_t>& rgb, const Components& comps, const Blob& blob,
                     const FrameInfo& frame, int k, Detection* det) const;
  // The pixels within k + 3 of the cap's edge (the fit's) and k + 2 to k + 5 beyond it (the ring's),
  // unmixed; false when there are too few or the background has the ball's colour.
  bool PooledPixels(const ImageView<const std::uint8_t>& rgb, const Eigen::Vector3d& axis, double rho, int k,
                    internal::PooledPass* out) const;
  // The fitted cap's signal to noise, colour, covariance and reason, and its measurement.
  // jackknife: the fit's spread when each sector of the ring is left out in turn (systematic errors of
  // one stretch of the edge: a background the ring's mean misses, a halo on one side).
  void PooledVerdict(const internal::PooledPass& pass, const CapFit& fit, double pred_var, const Eigen::Matrix3d& jackknife,
                     const FrameInfo& frame, int k, const internal::PooledStreak& streak, Detection* det) const;
  // (6) The occlusion check of a pooled cap (pooled_occlusion.cc): the outline read wedge by wedge, and
  // the cap refitted without the hidden wedges' pixels (which then leave *pass) when they show it hidden.
  internal::PooledCap PooledOcclusion(const CapFit& fit, const CapFitOptions& fit_options, double pixel,
                                      internal::PooledPass* pass) const;
  // With an exposure: the pooled blob's elongation beyond the box filter's own spread (pooled_streak.cc).
  internal::PooledStreak BlobStreak(const Components& comps, const Blob& blob, const Eigen::Vector3d& axis, int k) const;
  // The cap fit's options for a blob whose local pixel is `pixel` rad (both measurements').
  CapFitOptions FitOptions(double pixel) const;
  // The eye's own rotation during the exposure across the direction `axis` (rad; 0 without one).
  double EyeSweep(const FrameInfo& frame, const Eigen::Vector3d& axis) const;
  // The measurement from the cone (axis, rho) with the covariance of (t_az, t_el, rho): stamped at
  // mid-exposure, range = R / sin(rho), and its covariance by the Jacobian plus the depth floors; the
  // detection keeps it as the image showed it and as the observer sees it (neural noise added).
  void SetMeasurement(const Eigen::Vector3d& axis, double rho, const Eigen::Matrix3d& cov, const FrameInfo& frame,
                      Detection* det) const;
  // With an exposure (retinal_motion.cc): the streak from the coverage's anisotropy about `axis` (its
  // second moments' (m00 - m11, 2 m01) in the tangent plane there, L^2 / 12 (cos 2 phi, sin 2 phi) for
  // a disc swept by L along phi) with the sigma of its components from the pixels' noise; rho the
  // ball's angular radius (a share of its disc's moment rho^2 / 4 is the anisotropy's floor).
  void SetStreak(const Eigen::Vector3d& axis, double rho, const Eigen::Vector2d& anisotropy, double sigma, double pixel,
                 Detection* det) const;
  // Then the swept cap (perception/swept_cap_fit.h) fitted to the same coverages from that streak:
  // its streak and covariance replace the moments' when the fit holds.
  void FitStreak(std::span<const CoverageSample> samples, const Eigen::Vector3d& axis, double rho,
                 const Eigen::Vector2d& anisotropy, double pixel, Detection* det) const;
  // A streak t (rad, in the tangent basis at axis) with covariance C, resolved or an upper bound only.
  void StoreStreak(const Eigen::Vector3d& axis, double length, const Eigen::Vector2d& t, const Eigen::Matrix2d& C,
                   bool resolved, Detection* det) const;
  // Whether the cap, with a pixel's margin, lies wholly on valid pixels of the image.
  bool CapInsideImage(const Eigen::Vector3d& axis, double rho, double pixel) const;
  // Predicted coverage of the cap summed over the image's pixels (solid angle): the part inside.
  double PredictedInImage(const Eigen::Vector3d& axis, double rho) const;
  const PixelGeometry& At(int x, int y) const { return px_[static_cast<std::size_t>(y) * W_ + x]; }

  const internal::ChromaClassifier chroma_;
  const int W_, H_;
  std::vector<PixelGeometry> px_;
  const Eigen::Vector3f c_ball_;
  std::optional<NeuralNoise> neural_;
  double inscribed_rad_ = 0.0;  // every direction this close to the visual axis lands on a valid pixel
  // With a noisy sensor: the pooling radius the noise asks for (0: a pixel tells), and the
  // classifiers of the pooled image, [k - 1] for radius k.
  int pool_k_ = 0;
  std::vector<internal::ChromaClassifier> pooled_chroma_;
  std::vector<float> unclamp_;                // a pooled mean in [0, 1] (4096 steps) -> the colour it says
  std::vector<std::uint8_t> pooled_to_srgb_;  // ... as an sRGB byte
  std::vector<std::uint8_t> linear_to_srgb_;  // a linear value in [0, 1] (4096 steps) as an sRGB byte
  // The binned detectors, [s] for s x s bins.
  mutable std::array<std::unique_ptr<Binned>, DetectorOptions::kMaxBinning + 1> binned_;
  mutable std::array<std::once_flag, DetectorOptions::kMaxBinning + 1> binned_once_;
  double tolerance_ = 0.0;         // chromaticity tolerance, widened by the colour's range (vary.*)
  double radius_rel_sigma_ = 0.0;  // the observer's uncertainty of the ball's size (vary.*), relative
};

// The detector of the image binned s x s: its own pixel geometry, through the binned camera model.
struct BallDetector::Impl::Binned {
  Binned(const CameraModel& base, int s, DetectorOptions o) : camera(base, s), impl(camera, Unbinned(o)) {}
  static DetectorOptions Unbinned(DetectorOptions o) {
    o.binned_radius_px = 0.0;
    return o;
  }
  internal::BinnedCamera camera;
  BallDetector::Impl impl;
};

}  // namespace eyecatch::perception
