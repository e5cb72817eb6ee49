#include "render/internal/adaptive_sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/float_math.h"

namespace eyecatch::render::internal {
namespace {

// The first pass's arrays as restrict pointers: the flags written are bytes, which may alias anything,
// and through the vectors every store would reload them (no vectorising).
struct Look {
  const std::int32_t* __restrict shape;
  const float* __restrict depth;
  const std::uint8_t *__restrict r, *__restrict g, *__restrict b;
};

// 1 when pixels a and b differ by one of the header's tests, 0 when either is invalid. Branch-free (it
// vectorises): two sky pixels compare inf - inf = NaN, which is false.
[[gnu::always_inline]] inline std::uint8_t Differ(const Look& l, std::size_t a, std::size_t b, int threshold) {
  const std::int32_t sa = l.shape[a], sb = l.shape[b];
  const float da = l.depth[a], db = l.depth[b];
  const int colour = static_cast<int>(std::abs(l.r[a] - l.r[b]) > threshold) |
                     static_cast<int>(std::abs(l.g[a] - l.g[b]) > threshold) |
                     static_cast<int>(std::abs(l.b[a] - l.b[b]) > threshold);
  const int differ = static_cast<int>(sa != sb) | static_cast<int>(std::abs(da - db) > kDepthRatio * std::min(da, db)) | colour;
  return static_cast<std::uint8_t>(differ & static_cast<int>(sa != kInvalidPixel) & static_cast<int>(sb != kInvalidPixel));
}

bool Any(const std::uint8_t* flags, int width, int xa, int xb, int ya, int yb) {
  int any = 0;
  for (int y = ya; y < yb; ++y) {
    const std::uint8_t* row = flags + static_cast<std::size_t>(y) * width;
    for (int x = xa; x < xb; ++x) any |= row[x];
  }
  return any != 0;
}

}  // namespace

void FirstLook::Resize(int w, int h) {
  width = w, height = h;
  const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  // No fill: pass 1 writes every pixel.
  shape.resize(n);
  depth.resize(n);
  for (auto* c : {&r, &g, &b, &moving}) c->resize(n);
}

EYECATCH_SIMD_CLONES
void MarkPairs(const FirstLook& look, float threshold_levels, int y0, int y1, std::uint8_t* __restrict right,
               std::uint8_t* __restrict down) {
  const int W = look.width, H = look.height;
  const Look l{look.shape.data(), look.depth.data(), look.r.data(), look.g.data(), look.b.data()};
  // A colour step counts when it exceeds the threshold: integer steps above its floor.
  const int threshold = static_cast<int>(std::floor(threshold_levels));
  for (int y = y0; y < y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * W;
    for (int x = 0; x + 1 < W; ++x) right[row + x] = Differ(l, row + x, row + x + 1, threshold);
    right[row + W - 1] = 0;
    if (y + 1 < H) {
      for (int x = 0; x < W; ++x) down[row + x] = Differ(l, row + x, row + x + W, threshold);
    } else {
      std::fill_n(down + row, W, std::uint8_t{0});
    }
  }
}

EYECATCH_SIMD_CLONES
void MarkEdges(const FirstLook& look, const std::uint8_t* __restrict right, const std::uint8_t* __restrict down,
               int y0, int y1, std::uint8_t* __restrict edge) {
  const int W = look.width;
  const std::uint8_t* __restrict moving = look.moving.data();
  for (int y = y0; y < y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * W;
    const std::uint8_t* up = y > 0 ? down + row - W : nullptr;  // the pairs with the row above
    for (int x = 0; x < W; ++x) {
      const std::size_t i = row + x;
      const std::uint8_t left = x > 0 ? right[i - 1] : std::uint8_t{0};
      edge[i] = static_cast<std::uint8_t>(moving[i] | right[i] | left | down[i] | (up ? up[x] : 0));
    }
  }
}

std::uint16_t RefinedPackets(const std::uint8_t* edge, int width, int height, int x0, int y0) {
  std::uint16_t refined = 0;
  for (int blk = 0; blk < 16; ++blk) {
    const int bx = x0 + 4 * (blk % 4), by = y0 + 4 * (blk / 4);
    if (bx >= width || by >= height) continue;
    const int xa = std::max(bx - 1, 0), xb = std::min(bx + 5, width), ya = std::max(by - 1, 0), yb = std::min(by + 5, height);
    if (Any(edge, width, xa, xb, ya, yb)) refined = static_cast<std::uint16_t>(refined | (1u << blk));
  }
  return refined;
}

}  // namespace eyecatch::render::internal
