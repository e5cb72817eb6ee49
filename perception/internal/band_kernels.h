#pragma once
// The edge band's per-pixel arithmetic (internal/edge_coverage.h) in batches over a blob's hundred-odd
// band pixels, as kernels over structures of arrays without branches, so that they run in vector lanes
// (EYECATCH_SIMD_CLONES): the probe boxes (the first two steps outwards; the few pixels that need more
// go on one at a time), the ring medians, the unmixing. Each gives the bits of its scalar definition
// on every machine.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace eyecatch::perception::internal {

// A pixel of a region.
struct RegionPixel {
  std::int32_t x, y;
};

// For each pixel, the first box outwards from `centroid` that holds 3 or more ring pixels: from the
// pixel p and the unit direction o = (p - centroid) / |p - centroid| (0 if |p - centroid| <= 1e-9),
// the box centred on the rounding (halves away from 0) of p + s o for s = 1.5, 2, ..., 5 (a box
// centred more than a pixel off the region holds none of its pixels). counts: each cell's count of
// ring pixels in its 3x3 box, on a grid of row length `stride` around the region w x h with `pad`
// cells on every side (pad >= 2). centre: the box centre's grid index, or -1.
void FirstRingBoxes(std::span<const RegionPixel> pixels, const Eigen::Vector2d& centroid, const std::int32_t* counts,
                    int stride, int pad, int w, int h, std::int32_t* centre);

// For each centre (an index into a grid of row length `stride` whose 3x3 box around it lies in the
// grid), the ring pixel of median brightness in the box: the grid holds each ring pixel's brightness
// and +inf elsewhere; of the n finite values the one of rank n / 2 (from 0), of equal ones the first
// in row order. pick: its box position 0..8 in row order, or -1 when n < 3 (too few for a median).
void BoxMedianPicks(const float* grid, int stride, std::span<const std::int32_t> centres, std::int32_t* pick);

// Colours as three planes.
struct ColourPlanes {
  std::vector<float> r, g, b;
  std::size_t size() const { return r.size(); }
  void push_back(const Eigen::Vector3f& v) { r.push_back(v.x()), g.push_back(v.y()), b.push_back(v.z()); }
  void clear() { r.clear(), g.clear(), b.clear(); }
  void reserve(std::size_t n) { r.reserve(n), g.reserve(n), b.reserve(n); }
};

// Each pixel's colour p unmixed into the ball's colour direction c (unit) and its background g,
// p = a c + beta g by least squares: alpha = 1 - beta, ball = a (the ball's part of the radiance),
// ok = 0 where the background has the ball's colour or is zero (det <= 1e-4 |g|^2; alpha and ball
// undefined).
// In Eigen's order for float 3-vectors (x . y = x0 y0 + (x1 y1 + x2 y2)), so that these are the bits
// of the expressions written with Eigen::Vector3f.
void Unmix(const Eigen::Vector3f& c, const ColourPlanes& p, const ColourPlanes& g, float* alpha, float* ball,
           std::uint8_t* ok);

}  // namespace eyecatch::perception::internal
