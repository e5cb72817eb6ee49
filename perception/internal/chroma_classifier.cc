#include "perception/internal/chroma_classifier.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/float_math.h"

namespace eyecatch::perception::internal {
namespace {

double SrgbToLinear(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

// Distance from x to the interval [lo, hi].
double Outside(double x, double lo, double hi) { return x < lo ? lo - x : x > hi ? x - hi : 0.0; }

// The table's verdict on each pixel of a row (1: may pass), and whether any may: a gather per pixel,
// so it vectorises where the machine gathers.
EYECATCH_SIMD_CLONES
std::uint32_t TableBits(const std::uint8_t* __restrict row, int n, const std::uint32_t* __restrict maybe,
                        std::uint8_t* __restrict m) {
  std::uint32_t any = 0;
  for (int x = 0; x < n; ++x) {
    const std::uint32_t r = row[3 * x], g = row[3 * x + 1], b = row[3 * x + 2];
    const std::uint32_t bit = (maybe[((r >> 3) << 5) | (g >> 3)] >> (b >> 3)) & 1u;
    m[x] = static_cast<std::uint8_t>(bit);
    any |= bit;
  }
  return any;
}

}  // namespace

ChromaClassifier::ChromaClassifier(const Eigen::Vector3d& ball_color, double tolerance, double min_brightness)
    : chroma_((ball_color / ball_color.sum()).cast<float>()),
      direction_(ball_color.normalized().cast<float>()),
      tol2_(static_cast<float>(tolerance * tolerance)),
      min_sum_(static_cast<float>(min_brightness)) {
  EYECATCH_CHECK(ball_color.sum() > 0 && tolerance > 0, "bad ball colour or tolerance");
  for (int v = 0; v < 256; ++v) linear_[v] = static_cast<float>(SrgbToLinear(v / 255.0));
  // A cell holds the bytes [8 i, 8 i + 7] of each channel.
  auto lo = [&](int i) { return static_cast<double>(linear_[8 * i]); };
  auto hi = [&](int i) { return static_cast<double>(linear_[8 * i + 7]); };
  const Eigen::Vector3d c = ball_color / ball_color.sum();
  for (int i = 0; i < 32; ++i) {
    for (int j = 0; j < 32; ++j) {
      for (int k = 0; k < 32; ++k) {
        const double r0 = lo(i), r1 = hi(i), g0 = lo(j), g1 = hi(j), b0 = lo(k), b1 = hi(k);
        if (r1 + g1 + b1 <= min_brightness) continue;
        if (r0 + g0 + b0 <= 0.0) {  // the black corner: any chromaticity
          maybe_[(i << 5) | j] |= 1u << k;
          continue;
        }
        const double dr = Outside(c.x(), r0 / (r0 + g1 + b1), r1 / (r1 + g0 + b0));
        const double dg = Outside(c.y(), g0 / (g0 + r1 + b1), g1 / (g1 + r0 + b0));
        const double db = Outside(c.z(), b0 / (b0 + r1 + g1), b1 / (b1 + r0 + g0));
        // 1e-6: float rounding in the exact test must not let a pixel pass that the bound excluded.
        if (dr * dr + dg * dg + db * db < tolerance * tolerance * (1 + 1e-6)) maybe_[(i << 5) | j] |= 1u << k;
      }
    }
  }
}

bool ChromaClassifier::Exact(float r, float g, float b) const {
  const float sum = r + g + b;
  if (!(sum > min_sum_)) return false;
  // |rgb / sum - c| < tol  <=>  |rgb - sum c|^2 < tol^2 sum^2: no division, no root.
  const float er = r - sum * chroma_.x(), eg = g - sum * chroma_.y(), eb = b - sum * chroma_.z();
  return er * er + eg * eg + eb * eb < tol2_ * sum * sum;
}

bool ChromaClassifier::IsBallColoured(const std::uint8_t* p) const {
  if (!((maybe_[((p[0] >> 3) << 5) | (p[1] >> 3)] >> (p[2] >> 3)) & 1u)) return false;
  return Exact(linear_[p[0]], linear_[p[1]], linear_[p[2]]);
}

Window ChromaClassifier::Classify(const ImageView<const std::uint8_t>& rgb, const Window& w, std::uint8_t* mask) const {
  int x0 = w.width, y0 = w.height, x1 = -1, y1 = -1;
  const std::uint32_t* maybe = maybe_.data();
  for (int y = 0; y < w.height; ++y) {
    const std::uint8_t* row = rgb.row(w.y + y) + 3 * w.x;
    std::uint8_t* m = mask + static_cast<std::ptrdiff_t>(y) * w.width;
    // First the table, without branches (it rules out almost every pixel), then the exact test on the
    // few it leaves.
    if (!TableBits(row, w.width, maybe, m)) continue;
    bool found = false;
    for (int x = 0; x < w.width; ++x) {
      if (!m[x]) continue;
      const std::uint8_t* p = row + 3 * x;
      const bool ball = Exact(linear_[p[0]], linear_[p[1]], linear_[p[2]]);
      m[x] = ball ? 255 : 0;
      if (ball) x0 = std::min(x0, x), x1 = std::max(x1, x), found = true;
    }
    if (found) y0 = std::min(y0, y), y1 = y;
  }
  if (x1 < 0) return {0, 0, 0, 0};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace eyecatch::perception::internal
