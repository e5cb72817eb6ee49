#include "perception/internal/edge_coverage.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <optional>
#include <utility>

namespace eyecatch::perception::internal {
namespace {

// Box sums of colour and count over a mask, by an integral image.
class BoxMeans {
 public:
  BoxMeans(const ImageView<const std::uint8_t>& rgb, int x0, int y0, int w, int h, const std::vector<std::uint8_t>& mask,
           const std::array<float, 256>& lin)
      : w_(w), h_(h), iw_(w + 1), sum_(static_cast<std::size_t>(iw_) * (h + 1), Eigen::Vector4f::Zero()) {
    for (int y = 0; y < h; ++y) {
      Eigen::Vector4f row = Eigen::Vector4f::Zero();
      const std::uint8_t* p = rgb.row(y0 + y) + 3 * x0;
      for (int x = 0; x < w; ++x, p += 3) {
        if (mask[y * w + x]) row += Eigen::Vector4f(lin[p[0]], lin[p[1]], lin[p[2]], 1.0f);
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

}  // namespace

std::vector<std::uint8_t> ChessboardDistance(const std::vector<std::uint8_t>& mask, int w, int h, bool outside_set) {
  // Bit-parallel: a row's pixels are the bits of 64-bit words, and the set within distance k is the
  // set within k - 1 dilated by the 3x3 square (ORs of shifted rows), so each level costs a few
  // operations per 64 pixels; a pixel is written once, when a level first reaches it.
  const int words = (w + 63) / 64;
  const std::uint64_t last_word = w % 64 == 0 ? ~0ull : (1ull << (w % 64)) - 1;  // valid bits of a row's last word
  std::vector<std::uint8_t> d(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = mask[i] ? 0 : kChessboardFar;
  std::vector<std::uint64_t> cur(static_cast<std::size_t>(words) * h, 0), next(cur.size());
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = mask.data() + static_cast<std::size_t>(y) * w;
    for (int k = 0; k < words; ++k) {
      std::uint64_t bits = 0;
      const int n = std::min(64, w - 64 * k);
      for (int b = 0; b < n; ++b) bits |= static_cast<std::uint64_t>(row[64 * k + b] != 0) << b;
      cur[static_cast<std::size_t>(y) * words + k] = bits;
    }
  }
  const std::uint64_t beyond = outside_set ? ~0ull : 0ull;  // what lies past the region's edge
  std::vector<std::uint64_t> col(words);
  for (int level = 1; level < kChessboardFar; ++level) {
    bool grew = false;
    for (int y = 0; y < h; ++y) {
      // The vertical OR of the three rows, then the horizontal one (carrying across words).
      for (int k = 0; k < words; ++k) {
        const std::uint64_t up = y > 0 ? cur[(y - 1) * words + k] : beyond;
        const std::uint64_t down = y + 1 < h ? cur[(y + 1) * words + k] : beyond;
        col[k] = up | cur[y * words + k] | down;
        if (k == words - 1 && outside_set) col[k] |= ~last_word;  // the pixel right of the row's end
      }
      for (int k = 0; k < words; ++k) {
        const std::uint64_t left_in = k > 0 ? col[k - 1] >> 63 : beyond & 1ull;         // the pixel at x - 1 of bit 0
        const std::uint64_t right_in = k + 1 < words ? col[k + 1] << 63 : beyond << 63;  // at x + 1 of bit 63
        std::uint64_t grown = col[k] | (col[k] << 1) | left_in | (col[k] >> 1) | right_in;
        if (k == words - 1) grown &= last_word;
        const std::size_t i = static_cast<std::size_t>(y) * words + k;
        next[i] = grown;
        for (std::uint64_t fresh = grown & ~cur[i]; fresh; fresh &= fresh - 1) {
          d[static_cast<std::size_t>(y) * w + 64 * k + std::countr_zero(fresh)] = static_cast<std::uint8_t>(level);
          grew = true;
        }
      }
    }
    if (!grew) break;
    cur.swap(next);
  }
  return d;
}

namespace {

// One pixel's coverage from p = a c + beta g (least squares; a = alpha L with L the ball's brightness
// there, free since shading varies over the ball): alpha = 1 - beta.
std::optional<float> Unmix(const Eigen::Vector3f& p, const Eigen::Vector3f& g, const Eigen::Vector3f& c,
                           float* ball = nullptr) {
  const float cg = c.dot(g), gg = g.squaredNorm();
  const float det = gg - cg * cg;  // |c| = 1
  if (!(det > 1e-4f * gg)) return std::nullopt;  // the background has the ball's colour
  const float beta = (g.dot(p) - cg * c.dot(p)) / det;
  if (ball) *ball = c.dot(p) - beta * cg;  // a: the ball's part of the pixel's radiance
  return 1.0f - beta;
}

// The background pixel of median brightness in the 3x3 box around (cx, cy), if it holds 3 or more
// (a median, since bright mortar lines or a checker edge would pull a mean): its index, or -1.
// brightness: each background pixel's r + g + b. Of equal brightnesses, the first in row order.
int MedianBackground(const std::vector<float>& brightness, int w, int h, const std::vector<std::uint8_t>& background,
                     int cx, int cy) {
  float v[9];
  int index[9], n = 0;
  for (int yy = std::max(0, cy - 1); yy <= std::min(h - 1, cy + 1); ++yy) {
    for (int xx = std::max(0, cx - 1); xx <= std::min(w - 1, cx + 1); ++xx) {
      const int i = yy * w + xx;
      v[n] = brightness[i], index[n] = i;
      n += background[i] != 0;
    }
  }
  if (n < 3) return -1;
  // The element of rank n / 2: fewer than n / 2 + 1 below it, at least that many at or below it.
  const int rank = n / 2;
  for (int i = 0; i < n; ++i) {
    int below = 0, at_or_below = 0;
    for (int j = 0; j < n; ++j) below += v[j] < v[i], at_or_below += v[j] <= v[i];
    if (below <= rank && rank < at_or_below) return index[i];
  }
  return index[rank];  // not reached (NaN aside)
}

// std::lround without the library call (ties away from zero).
int RoundHalfAway(double v) {
  const double a = std::abs(v);
  const int r = static_cast<int>(a);  // a - r is exact
  const int k = a - r >= 0.5 ? r + 1 : r;
  return v < 0 ? -k : k;
}

// The medians of one ring, each box's computed once (neighbouring band pixels probe the same boxes),
// and the box means, built only if a probe finds no median.
class RingBackground {
 public:
  RingBackground(const ImageView<const std::uint8_t>& rgb, int x0, int y0, const std::vector<Eigen::Vector3f>& colour,
                 int w, int h, std::vector<std::uint8_t> ring, const std::array<float, 256>& lin)
      : rgb_(rgb), x0_(x0), y0_(y0), colour_(colour), w_(w), h_(h), ring_(std::move(ring)), lin_(lin),
        brightness_(colour.size()), median_(static_cast<std::size_t>(w) * h, kUnknown) {
    for (std::size_t i = 0; i < colour.size(); ++i) brightness_[i] = ring_[i] ? colour[i].sum() : 0.0f;
  }
  std::optional<Eigen::Vector3f> Median(int cx, int cy) {
    int k;
    if (cx < 0 || cy < 0 || cx >= w_ || cy >= h_) {
      k = MedianBackground(brightness_, w_, h_, ring_, cx, cy);
    } else {
      int& memo = median_[static_cast<std::size_t>(cy) * w_ + cx];
      if (memo == kUnknown) memo = MedianBackground(brightness_, w_, h_, ring_, cx, cy);
      k = memo;
    }
    if (k < 0) return std::nullopt;
    return colour_[k];
  }
  const BoxMeans& means() {
    if (!means_) means_.emplace(rgb_, x0_, y0_, w_, h_, ring_, lin_);
    return *means_;
  }

 private:
  static constexpr int kUnknown = -2;
  const ImageView<const std::uint8_t>& rgb_;
  int x0_, y0_;
  const std::vector<Eigen::Vector3f>& colour_;
  int w_, h_;
  std::vector<std::uint8_t> ring_;
  const std::array<float, 256>& lin_;
  std::vector<float> brightness_;
  std::vector<int> median_;
  std::optional<BoxMeans> means_;
};

}  // namespace

EdgeCoverage MeasureCoverage(const ImageView<const std::uint8_t>& rgb, int x0, int y0, int w, int h,
                             const std::vector<std::uint8_t>& blob, const std::vector<std::uint8_t>& other,
                             const ChromaClassifier& chroma, int max_growth) {
  EdgeCoverage c;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<std::uint8_t> not_blob(n);
  for (std::size_t i = 0; i < n; ++i) not_blob[i] = !blob[i];
  c.inside = ChessboardDistance(not_blob, w, h, true);
  const auto& lin = chroma.linear_table();
  const Eigen::Vector3f cb = chroma.ball_direction();
  std::vector<Eigen::Vector3f> colour(n);  // linear RGB of the region, once
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* p = rgb.row(y0 + y) + 3 * x0;
    for (int x = 0; x < w; ++x, p += 3) colour[y * w + x] = Eigen::Vector3f(lin[p[0]], lin[p[1]], lin[p[2]]);
  }
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  int count = 0;
  float ball_ref = 0.0f;  // the blob's mean radiance along the ball's colour
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!blob[i]) continue;
      centroid += Eigen::Vector2d(static_cast<double>(x), static_cast<double>(y)), ++count;
      ball_ref += cb.dot(colour[i]);
    }
  }
  centroid /= std::max(1, count);
  ball_ref /= static_cast<float>(std::max(1, count));
  // The background ring of a set (2-4 px outside it, not another blob) and, for a pixel, the nearest
  // side of it outwards from the blob's centroid.
  auto ring_of = [&](const std::vector<std::uint8_t>& outside) {
    std::vector<std::uint8_t> ring(n);
    for (std::size_t i = 0; i < n; ++i) ring[i] = outside[i] >= 2 && outside[i] <= 4 && !other[i];
    return ring;
  };
  auto background_for = [&](RingBackground& ring, int x, int y) {
    Eigen::Vector2d out = Eigen::Vector2d(x, y) - centroid;
    out = out.norm() > 1e-9 ? Eigen::Vector2d(out.normalized()) : Eigen::Vector2d::Zero();
    std::optional<Eigen::Vector3f> g;
    for (double step = 1.5; step <= 5.01 && !g; step += 0.5) {
      g = ring.Median(RoundHalfAway(x + step * out.x()), RoundHalfAway(y + step * out.y()));
    }
    if (!g) g = ring.means().Mean(x, y, 3);
    if (!g) g = ring.means().All();
    return g;
  };

  // The soft blob: a streak's tail (the ball swept over the exposure covers its pixels only part of
  // the time, too little to pass the chroma test) reaches beyond the edge band; unmixed against a ring
  // that lies on it, the band's coverage would be too low and the tail's lost. Grown from the band
  // outwards, one pixel at a time, by the pixels that unmix to a clear share of the ball (alpha over
  // kTail, with the ball's radiance behind it at least half the blob's: a dark texture unmixes to some
  // alpha with no ball in it) that fades (no more than kRise above its neighbours in the set: a tail
  // fades outwards, a texture does not), each against the ring beyond the set so far. A sharp edge
  // does not grow (its band ends the coverage), so then nothing changes.
  constexpr float kTail = 0.15f, kRise = 0.1f;
  std::vector<std::uint8_t> soft = blob;
  std::vector<std::uint8_t> outside = ChessboardDistance(blob, w, h, false);
  if (max_growth > 0 && ball_ref > 0.0f) {
    std::vector<std::uint8_t> set(n);
    std::vector<float> grown_alpha(n, 1.0f);  // the band's counts as 1
    for (std::size_t i = 0; i < n; ++i) set[i] = outside[i] <= 1;
    bool grown = false;
    for (int pass = 0; pass < max_growth; ++pass) {
      const std::vector<std::uint8_t> d = ChessboardDistance(set, w, h, false);
      RingBackground ring(rgb, x0, y0, colour, w, h, ring_of(d), lin);
      std::vector<std::pair<std::size_t, float>> added;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          if (d[i] != 1 || other[i]) continue;
          float parent = 0.0f;
          for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy) {
            for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) {
              if (set[yy * w + xx]) parent = std::max(parent, grown_alpha[yy * w + xx]);
            }
          }
          const auto g = background_for(ring, x, y);
          float ball = 0.0f;
          const auto a = g ? Unmix(colour[i], *g, cb, &ball) : std::nullopt;
          if (a && *a > kTail && *a < parent + kRise && ball > 0.5f * *a * ball_ref) added.push_back({i, *a});
        }
      }
      if (added.empty()) break;
      for (const auto& [i, a] : added) set[i] = 1, grown_alpha[i] = a;
      grown = true;
    }
    if (grown) {
      soft = set;
      outside = ChessboardDistance(soft, w, h, false);
      c.grown = true;
      for (int y = 0; y < h && !c.reaches_region_edge; ++y) {
        for (int x = 0; x < w; ++x) {
          if (soft[y * w + x] && (x < 5 || y < 5 || x >= w - 5 || y >= h - 5)) {
            c.reaches_region_edge = true;
            break;
          }
        }
      }
    }
  }
  c.outside = outside;
  RingBackground background(rgb, x0, y0, colour, w, h, ring_of(c.outside), lin);
  c.resolved = false;
  for (std::size_t i = 0; i < n; ++i) c.resolved = c.resolved || c.Interior(i);
  c.alpha.assign(n, 0.0f);
  c.band.assign(n, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      if (!c.Near(i)) continue;
      if (c.Interior(i)) {
        c.alpha[i] = 1.0f;
        continue;
      }
      c.band[i] = 1;
      // The background: the nearest side of the ring, outwards from the blob's centroid.
      const std::optional<Eigen::Vector3f> g = background_for(background, x, y);
      std::optional<float> a;
      if (g) a = Unmix(colour[i], *g, cb);
      c.alpha[i] = a ? std::clamp(*a, -0.5f, 1.5f) : (blob[i] ? 1.0f : 0.0f);
    }
  }
  return c;
}

}  // namespace eyecatch::perception::internal
