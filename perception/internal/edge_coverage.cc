#include "perception/internal/edge_coverage.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>
#include <span>

#include "perception/internal/band_kernels.h"

namespace eyecatch::perception::internal {
namespace {

// The region's linear colours, looked up where they are needed (most of the region never is).
class RegionColour {
 public:
  RegionColour(const ImageView<const std::uint8_t>& rgb, int x0, int y0, const std::array<float, 256>& lin)
      : origin_(rgb.row(y0) + 3 * x0), stride_(rgb.row_stride()), lin_(lin.data()) {}
  Eigen::Vector3f At(int x, int y) const {
    const std::uint8_t* p = origin_ + y * stride_ + 3 * x;
    return {lin_[p[0]], lin_[p[1]], lin_[p[2]]};
  }

 private:
  // The region's first pixel, the row stride and the table held directly: a lookup is then one
  // multiply-add (through the view and its reference it cost a third of the band's unmixing).
  const std::uint8_t* origin_;
  std::ptrdiff_t stride_;
  const float* lin_;
};

// Box sums of colour and count over a mask, by an integral image.
class BoxMeans {
 public:
  BoxMeans(const RegionColour& colour, int w, int h, const std::vector<std::uint8_t>& mask)
      : w_(w), h_(h), iw_(w + 1), sum_(static_cast<std::size_t>(iw_) * (h + 1), Eigen::Vector4f::Zero()) {
    for (int y = 0; y < h; ++y) {
      Eigen::Vector4f row = Eigen::Vector4f::Zero();
      for (int x = 0; x < w; ++x) {
        if (mask[y * w + x]) {
          const Eigen::Vector3f c = colour.At(x, y);
          row += Eigen::Vector4f(c.x(), c.y(), c.z(), 1.0f);
        }
        sum_[(y + 1) * iw_ + x + 1] = sum_[y * iw_ + x + 1] + row;
      }
    }
  }
  std::optional<Eigen::Vector3f> Mean(int x, int y, int r) const {
    const int ax = std::clamp(x - r, 0, w_), ay = std::clamp(y - r, 0, h_);
    const int bx = std::clamp(x + r + 1, 0, w_), by = std::clamp(y + r + 1, 0, h_);
    if (bx <= ax || by <= ay) return std::nullopt;
    const Eigen::Vector4f s = sum_[by * iw_ + bx] - sum_[ay * iw_ + bx] - sum_[by * iw_ + ax] + sum_[ay * iw_ + ax];
    if (s[3] < 0.5f) return std::nullopt;
    return Eigen::Vector3f(s.head<3>() / s[3]);
  }
  std::optional<Eigen::Vector3f> All() const { return Mean(w_ / 2, h_ / 2, std::max(w_, h_)); }

 private:
  int w_, h_, iw_;
  std::vector<Eigen::Vector4f> sum_;
};

// f(x, y) for each nonzero byte of a w x h mask, in row order: eight bytes at a time, so that the
// few set pixels of a region cost no branch per pixel.
template <typename F>
void ForEachSet(const std::uint8_t* mask, int w, int h, F&& f) {
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = mask + static_cast<std::size_t>(y) * w;
    int x = 0;
    if constexpr (std::endian::native == std::endian::little) {
      for (; x + 8 <= w; x += 8) {
        for (std::uint64_t bits = PackBytes8(row + x); bits; bits &= bits - 1) f(x + std::countr_zero(bits), y);
      }
    }
    for (; x < w; ++x) {
      if (row[x]) f(x, y);
    }
  }
}

}  // namespace

namespace {

// RingBackground's working arrays, kept across calls (see MeasureCoverage).
struct RingScratch {
  std::vector<std::uint8_t> ring;                  // w x h: the ring
  std::vector<float> brightness;                   // r + g + b of its pixels, +inf elsewhere, kPad around
  std::vector<std::int32_t> counts, row_counts;    // its pixels in each cell's 3x3 box (and 1 x 3)
  std::vector<std::int32_t> box, centres, picks;   // each pixel's probe box, those found, their medians
  std::vector<int> of;                             // each pixel's index into centres, or -1
  ColourPlanes pixel_colour, background;
};

// The background of pixels near a blob from one ring (2-4 px outside a set, not another blob): for
// each, the ring pixel of median brightness in the 3x3 box around the first point outwards from the
// blob's centroid, 1.5 to 5 px in half-pixel steps, whose box holds 3 or more ring pixels (a median,
// since bright mortar lines or a checker edge would pull a mean; of equal brightnesses the first in
// row order); failing that, the mean of the ring within 3 px, or of the whole ring.
class RingBackground {
 public:
  // outside: the set's chessboard distance (w x h); other: the other blobs' mask.
  RingBackground(const RegionColour& colour, int w, int h, const std::vector<std::uint8_t>& outside,
                 const std::vector<std::uint8_t>& other, RingScratch& s)
      : colour_(colour), w_(w), h_(h), stride_(w + 2 * kPad), s_(s) {
    s_.ring.resize(outside.size());
    {
      const std::uint8_t *__restrict d = outside.data(), *__restrict o = other.data();
      std::uint8_t* __restrict ring = s_.ring.data();
      const std::size_t n = outside.size();
      for (std::size_t i = 0; i < n; ++i) ring[i] = (d[i] >= 2) & (d[i] <= 4) & (o[i] == 0);
    }
    const int cells = stride_ * (h + 2 * kPad);
    s_.brightness.assign(static_cast<std::size_t>(cells), INFINITY);
    s_.counts.assign(static_cast<std::size_t>(cells), 0), s_.row_counts.assign(static_cast<std::size_t>(cells), 0);
    ForEachSet(s_.ring.data(), w, h, [&](int x, int y) { s_.brightness[Index(x, y)] = colour.At(x, y).sum(); });
    // Each cell's ring pixels in its 3x3 box: the counts along rows, then down columns.
    for (int i = 1; i + 1 < cells; ++i) {
      s_.row_counts[i] = (s_.brightness[i - 1] < INFINITY) + (s_.brightness[i] < INFINITY) + (s_.brightness[i + 1] < INFINITY);
    }
    for (int i = stride_; i + stride_ < cells; ++i) {
      s_.counts[i] = s_.row_counts[i - stride_] + s_.row_counts[i] + s_.row_counts[i + stride_];
    }
  }

  // Each pixel's colour unmixed against its background (band_kernels.h: Unmix); ok = 0 also where it
  // has none.
  void Unmix(std::span<const RegionPixel> pixels, const Eigen::Vector2d& centroid, const Eigen::Vector3f& c,
             float* alpha, float* ball, std::uint8_t* ok) {
    // The probe boxes first (which needs only the count of ring pixels in each), then their medians
    // in a batch, then the fallbacks, then the unmixing in a batch.
    s_.box.resize(pixels.size());
    FirstRingBoxes(pixels, centroid, s_.counts.data(), stride_, kPad, w_, h_, s_.box.data());
    s_.centres.clear(), s_.of.assign(pixels.size(), -1);
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      if (s_.box[k] < 0) continue;
      s_.of[k] = static_cast<int>(s_.centres.size());
      s_.centres.push_back(s_.box[k]);
    }
    s_.picks.resize(s_.centres.size());
    BoxMedianPicks(s_.brightness.data(), stride_, s_.centres, s_.picks.data());
    s_.pixel_colour.clear(), s_.background.clear();
    s_.pixel_colour.reserve(pixels.size()), s_.background.reserve(pixels.size());
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const auto [x, y] = pixels[k];
      s_.pixel_colour.push_back(colour_.At(x, y));
      std::optional<Eigen::Vector3f> g;
      if (s_.of[k] >= 0) {
        const int pick = s_.picks[static_cast<std::size_t>(s_.of[k])];  // >= 0: the box holds 3 or more
        const int cell = s_.box[k] + (pick / 3 - 1) * stride_ + pick % 3 - 1;
        g = colour_.At(cell % stride_ - kPad, cell / stride_ - kPad);
      } else {
        g = means().Mean(x, y, 3);
        if (!g) g = means().All();
      }
      // None: zero, which the unmixing rejects (det = 0 is not above 1e-4 |g|^2 = 0).
      s_.background.push_back(g.value_or(Eigen::Vector3f::Zero()));
    }
    internal::Unmix(c, s_.pixel_colour, s_.background, alpha, ball, ok);
  }

 private:
  static constexpr int kPad = 2;  // a box centred one pixel off the region still lies in the grid
  int Index(int x, int y) const { return (y + kPad) * stride_ + x + kPad; }
  const BoxMeans& means() {
    if (!means_) means_.emplace(colour_, w_, h_, s_.ring);
    return *means_;
  }

  const RegionColour& colour_;
  int w_, h_, stride_;
  RingScratch& s_;
  std::optional<BoxMeans> means_;
};

// What MeasureCoverage works in, kept per thread across calls: a detection would otherwise spend a
// tenth of its time allocating and freeing these.
struct CoverageScratch {
  RingScratch ring;
  std::vector<std::uint8_t> set, d, ok;
  std::vector<float> grown_alpha, parents, alpha, ball;
  std::vector<RegionPixel> pixels;
};

// One measurement's inputs and scratch: the region's colours, the ball's colour direction, the blob's
// centroid and pixel count.
struct CoverageJob {
  const RegionColour& colour;
  Eigen::Vector3f cb;
  int w, h;
  const std::vector<std::uint8_t>& blob;
  const std::vector<std::uint8_t>& other;
  Eigen::Vector2d centroid;
  int count;
  CoverageScratch& s;

  // s.pixels unmixed against `ring` into s.alpha, s.ball and s.ok.
  void Unmix(RingBackground& ring) const {
    s.alpha.resize(s.pixels.size()), s.ball.resize(s.pixels.size()), s.ok.resize(s.pixels.size());
    ring.Unmix(s.pixels, centroid, cb, s.alpha.data(), s.ball.data(), s.ok.data());
  }
  std::size_t Index(const RegionPixel& p) const { return static_cast<std::size_t>(p.y) * w + p.x; }
};

// The blob's centroid (exact integer sums, so the same as summing in double) and pixel count.
Eigen::Vector2d BlobCentroid(const std::vector<std::uint8_t>& blob, int w, int h, int* count) {
  std::int64_t sum_x = 0, sum_y = 0;
  int n = 0;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = blob.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const int on = row[x] != 0;  // without a branch: a blob's rows switch twice
      sum_x += on * x, sum_y += on * y, n += on;
    }
  }
  *count = n;
  return Eigen::Vector2d(static_cast<double>(sum_x), static_cast<double>(sum_y)) / std::max(1, n);
}

// One pass of the soft blob's growth: the pixels just outside `set` (not another blob) unmixed against
// the ring beyond it, those that join marked in set and grown_alpha; false when none joins.
bool GrowOnce(const CoverageJob& j, float ball_ref, std::vector<std::uint8_t>& set, std::vector<float>& grown_alpha) {
  constexpr float kTail = 0.15f, kRise = 0.1f;
  const int w = j.w, h = j.h;
  CoverageScratch& s = j.s;
  ChessboardDistance(set, w, h, false, false, &s.d);
  RingBackground ring(j.colour, w, h, s.d, j.other, s.ring);
  s.pixels.clear(), s.parents.clear();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (s.d[i] != 1 || j.other[i]) continue;
      float parent = 0.0f;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy) {
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) {
          if (set[yy * w + xx]) parent = std::max(parent, grown_alpha[yy * w + xx]);
        }
      }
      s.pixels.push_back({x, y}), s.parents.push_back(parent);
    }
  }
  j.Unmix(ring);
  bool added = false;
  for (std::size_t k = 0; k < s.pixels.size(); ++k) {
    const float a = s.alpha[k];
    if (s.ok[k] && a > kTail && a < s.parents[k] + kRise && s.ball[k] > 0.5f * a * ball_ref) {
      const std::size_t i = j.Index(s.pixels[k]);
      set[i] = 1, grown_alpha[i] = a, added = true;
    }
  }
  return added;
}

// The soft blob: a streak's tail (the ball swept over the exposure covers its pixels only part of the
// time, too little to pass the chroma test) reaches beyond the edge band; unmixed against a ring that
// lies on it, the band's coverage would be too low and the tail's lost. Grown from the band outwards,
// one pixel at a time, by the pixels that unmix to a clear share of the ball (alpha over kTail, with the
// ball's radiance behind it at least half the blob's: a dark texture unmixes to some alpha with no ball
// in it) that fade (no more than kRise above their neighbours in the set: a tail fades outwards, a
// texture does not), each against the ring beyond the set so far. A sharp edge does not grow (its band
// ends the coverage), so then nothing changes. When it grows, c.outside is taken from the grown set.
void GrowSoftBlob(const CoverageJob& j, int max_growth, EdgeCoverage* c) {
  const int w = j.w, h = j.h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  // The blob's mean radiance along the ball's colour.
  float ball_ref = 0.0f;
  ForEachSet(j.blob.data(), w, h, [&](int x, int y) { ball_ref += j.cb.dot(j.colour.At(x, y)); });
  ball_ref /= static_cast<float>(std::max(1, j.count));
  if (!(ball_ref > 0.0f)) return;
  std::vector<std::uint8_t>& set = j.s.set;
  std::vector<float>& grown_alpha = j.s.grown_alpha;
  set.resize(n), grown_alpha.assign(n, 1.0f);  // the band's counts as 1
  for (std::size_t i = 0; i < n; ++i) set[i] = c->outside[i] <= 1;
  bool grown = false;
  for (int pass = 0; pass < max_growth && GrowOnce(j, ball_ref, set, grown_alpha); ++pass) grown = true;
  if (!grown) return;
  ChessboardDistance(set, w, h, false, false, &c->outside);
  c->grown = true;
  for (int y = 0; y < h && !c->reaches_region_edge; ++y) {
    for (int x = 0; x < w; ++x) {
      if (set[y * w + x] && (x < 5 || y < 5 || x >= w - 5 || y >= h - 5)) {
        c->reaches_region_edge = true;
        break;
      }
    }
  }
}

// Near the blob (dilated by a pixel): alpha 1 in its interior (eroded by a pixel), else in the band
// (measured next).
void MarkBand(std::size_t n, EdgeCoverage* c) {
  c->alpha.resize(n), c->band.resize(n);
  const std::uint8_t *__restrict d_out = c->outside.data(), *__restrict d_in = c->inside.data();
  float* __restrict a = c->alpha.data();
  std::uint8_t* __restrict band = c->band.data();
  std::uint8_t any_interior = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t near = d_out[i] <= 1, interior = d_in[i] >= 2;
    a[i] = (near & interior) ? 1.0f : 0.0f;
    band[i] = near & !interior;
    any_interior |= near & interior;
  }
  c->resolved = any_interior != 0;
}

}  // namespace

void MeasureCoverage(const ImageView<const std::uint8_t>& rgb, int x0, int y0, int w, int h,
                     const std::vector<std::uint8_t>& blob, const std::vector<std::uint8_t>& other,
                     const ChromaClassifier& chroma, int max_growth, bool unmix_interior, EdgeCoverage* out) {
  thread_local CoverageScratch s;
  EdgeCoverage& c = *out;
  c.resolved = c.grown = c.reaches_region_edge = false;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  ChessboardDistance(blob, w, h, true, /*complement=*/true, &c.inside);
  const RegionColour colour(rgb, x0, y0, chroma.linear_table());
  int count = 0;
  const Eigen::Vector2d centroid = BlobCentroid(blob, w, h, &count);
  const CoverageJob j{colour, chroma.ball_direction(), w, h, blob, other, centroid, count, s};
  ChessboardDistance(blob, w, h, false, false, &c.outside);
  if (max_growth > 0) GrowSoftBlob(j, max_growth, &c);
  RingBackground background(colour, w, h, c.outside, other, s.ring);
  MarkBand(n, &c);
  // The band's pixels against the nearest side of the ring, outwards from the blob's centroid.
  s.pixels.clear();
  ForEachSet(c.band.data(), w, h, [&](int x, int y) { s.pixels.push_back({x, y}); });
  j.Unmix(background);
  for (std::size_t k = 0; k < s.pixels.size(); ++k) {
    const std::size_t i = j.Index(s.pixels[k]);
    c.alpha[i] = s.ok[k] ? std::clamp(s.alpha[k], -0.5f, 1.5f) : (blob[i] ? 1.0f : 0.0f);
  }
  c.swept_alpha.clear();
  if (!unmix_interior) return;
  // The interior too, where a streak's ball was there for part of the exposure only.
  c.swept_alpha = c.alpha;
  s.pixels.clear();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (c.outside[i] <= 1 && c.inside[i] >= 2) s.pixels.push_back({x, y});
    }
  }
  j.Unmix(background);
  for (std::size_t k = 0; k < s.pixels.size(); ++k) {
    if (s.ok[k]) c.swept_alpha[j.Index(s.pixels[k])] = std::clamp(s.alpha[k], -0.5f, 1.5f);
  }
}

}  // namespace eyecatch::perception::internal
