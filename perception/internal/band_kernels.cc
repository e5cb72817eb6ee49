#include "perception/internal/band_kernels.h"

#include <cmath>

#include "core/check.h"
#include "core/float_math.h"

namespace eyecatch::perception::internal {
namespace {

// std::lround without the library call or a branch (ties away from zero).
inline std::int32_t RoundHalfAway(double v) {
  const double a = std::abs(v);
  const std::int32_t r = static_cast<std::int32_t>(a);  // a - r is exact
  const std::int32_t k = r + static_cast<std::int32_t>(a - r >= 0.5);
  return fmath::SelectInt(v < 0, -k, k);
}

// A pixel's unit direction from the centroid (0 when on it), divided always (no branch).
inline void Outwards(const RegionPixel& p, double cx, double cy, double* ox, double* oy) {
  const double dx = p.x - cx, dy = p.y - cy;
  const double norm = std::sqrt(dx * dx + dy * dy);
  const bool away = norm > 1e-9;
  const double qx = dx / norm, qy = dy / norm;
  *ox = away ? qx : 0.0, *oy = away ? qy : 0.0;
}

// The grid index of step s's box, if it holds enough ring pixels, else `none`.
inline std::int32_t ProbeStep(const RegionPixel& p, double ox, double oy, int s, const std::int32_t* counts,
                              int stride, int pad, int w, int h, std::int32_t none) {
  const double step = 1.5 + 0.5 * s;
  const std::int32_t px = RoundHalfAway(p.x + step * ox), py = RoundHalfAway(p.y + step * oy);
  const bool near = (px >= -1) & (py >= -1) & (px <= w) & (py <= h);
  const std::int32_t i = fmath::SelectInt(near, (py + pad) * stride + px + pad, 0);
  return fmath::SelectInt(near & (counts[i] >= 3), i, none);
}

// The first two steps in a lane per pixel (the first box nearly always holds enough: it lies on the
// ring); -1 where neither does.
constexpr int kLaneSteps = 2;
EYECATCH_SIMD_CLONES
void ProbeKernel(int m, const RegionPixel* __restrict pixels, double cx, double cy, const std::int32_t* __restrict counts,
                 int stride, int pad, int w, int h, std::int32_t* __restrict centre) {
  for (int k = 0; k < m; ++k) {
    double ox, oy;
    Outwards(pixels[k], cx, cy, &ox, &oy);
    std::int32_t chosen = -1;
#pragma GCC unroll 2
    for (int s = kLaneSteps - 1; s >= 0; --s) {  // backwards, so that the first wins
      chosen = ProbeStep(pixels[k], ox, oy, s, counts, stride, pad, w, h, chosen);
    }
    centre[k] = chosen;
  }
}

// A lane per centre: its nine values gathered, the rank of each counted against all nine (81 compares
// without a branch: cheaper than sorting so few, and the count gives the tie rule directly).
EYECATCH_SIMD_CLONES
void PickKernel(const float* __restrict grid, int stride, const std::int32_t* __restrict centres, int m,
                std::int32_t* __restrict pick) {
  const int off[9] = {-stride - 1, -stride, -stride + 1, -1, 0, 1, stride - 1, stride, stride + 1};
  for (int q = 0; q < m; ++q) {
    float v[9];
    int n = 0;
#pragma GCC unroll 9
    for (int k = 0; k < 9; ++k) v[k] = grid[centres[q] + off[k]], n += v[k] < INFINITY;
    const int rank = n >> 1;
    // The element of rank `rank`: fewer than rank + 1 below it, at least that many at or below it (an
    // infinite one never is: all n finite ones lie below it). Scanned backwards, so the first wins.
    std::int32_t chosen = -1;
#pragma GCC unroll 9
    for (int i = 8; i >= 0; --i) {
      int below = 0, at_or_below = 0;
#pragma GCC unroll 9
      for (int j = 0; j < 9; ++j) below += v[j] < v[i], at_or_below += v[j] <= v[i];
      chosen = fmath::SelectInt(below <= rank && rank < at_or_below, i, chosen);
    }
    pick[q] = fmath::SelectInt(n >= 3, chosen, -1);
  }
}

EYECATCH_SIMD_CLONES
void UnmixKernel(float c0, float c1, float c2, int m, const float* __restrict pr, const float* __restrict pg,
                 const float* __restrict pb, const float* __restrict gr, const float* __restrict gg,
                 const float* __restrict gb, float* __restrict alpha, float* __restrict ball,
                 std::uint8_t* __restrict ok) {
  for (int i = 0; i < m; ++i) {
    const float cg = c0 * gr[i] + (c1 * gg[i] + c2 * gb[i]);
    const float g2 = gr[i] * gr[i] + (gg[i] * gg[i] + gb[i] * gb[i]);
    const float det = g2 - cg * cg;  // |c| = 1
    const float cp = c0 * pr[i] + (c1 * pg[i] + c2 * pb[i]);
    const float gp = gr[i] * pr[i] + (gg[i] * pg[i] + gb[i] * pb[i]);
    const float beta = (gp - cg * cp) / det;
    alpha[i] = 1.0f - beta;
    ball[i] = cp - beta * cg;
    ok[i] = det > 1e-4f * g2;
  }
}

}  // namespace

void FirstRingBoxes(std::span<const RegionPixel> pixels, const Eigen::Vector2d& centroid, const std::int32_t* counts,
                    int stride, int pad, int w, int h, std::int32_t* centre) {
  EYECATCH_CHECK(pad >= 2, "the count grid needs two cells around the region");
  const double cx = centroid.x(), cy = centroid.y();
  ProbeKernel(static_cast<int>(pixels.size()), pixels.data(), cx, cy, counts, stride, pad, w, h, centre);
  // The few left, a pixel at a time from the third step outwards.
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    if (centre[k] >= 0) continue;
    double ox, oy;
    Outwards(pixels[k], cx, cy, &ox, &oy);
    for (int s = kLaneSteps; s < 8 && centre[k] < 0; ++s) {
      centre[k] = ProbeStep(pixels[k], ox, oy, s, counts, stride, pad, w, h, -1);
    }
  }
}

void BoxMedianPicks(const float* grid, int stride, std::span<const std::int32_t> centres, std::int32_t* pick) {
  PickKernel(grid, stride, centres.data(), static_cast<int>(centres.size()), pick);
}

void Unmix(const Eigen::Vector3f& c, const ColourPlanes& p, const ColourPlanes& g, float* alpha, float* ball,
           std::uint8_t* ok) {
  EYECATCH_CHECK(p.size() == g.size(), "pixel and background colours differ in number");
  UnmixKernel(c.x(), c.y(), c.z(), static_cast<int>(p.size()), p.r.data(), p.g.data(), p.b.data(), g.r.data(),
              g.g.data(), g.b.data(), alpha, ball, ok);
}

}  // namespace eyecatch::perception::internal
