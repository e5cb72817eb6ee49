#include "render/internal/adaptive_sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/float_math.h"

namespace eyecatch::render::internal {
namespace {

// 1 when pixels a and b differ by one of the header's tests, 0 when either is invalid. Branch-free (it
// vectorises): two sky pixels compare inf - inf = NaN, which is false.
[[gnu::always_inline]] inline std::uint8_t Differ(const FirstLook& look, std::size_t a, std::size_t b, int threshold) {
  const std::int32_t sa = look.shape[a], sb = look.shape[b];
  const float da = look.depth[a], db = look.depth[b];
  const int colour = static_cast<int>(std::abs(look.r[a] - look.r[b]) > threshold) |
                     static_cast<int>(std::abs(look.g[a] - look.g[b]) > threshold) |
                     static_cast<int>(std::abs(look.b[a] - look.b[b]) > threshold);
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
void MarkPairs(const FirstLook& look, float threshold_levels, int y0, int y1, std::uint8_t* right, std::uint8_t* down) {
  const int W = look.width, H = look.height;
  // A colour step counts when it exceeds the threshold: integer steps above its floor.
  const int threshold = static_cast<int>(std::floor(threshold_levels));
  for (int y = y0; y < y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * W;
    for (int x = 0; x + 1 < W; ++x) right[row + x] = Differ(look, row + x, row + x + 1, threshold);
    right[row + W - 1] = 0;
    if (y + 1 < H) {
      for (int x = 0; x < W; ++x) down[row + x] = Differ(look, row + x, row + x + W, threshold);
    } else {
      std::fill_n(down + row, W, std::uint8_t{0});
    }
  }
}

std::uint16_t RefinedPackets(const FirstLook& look, const std::uint8_t* right, const std::uint8_t* down, int x0, int y0) {
  const int W = look.width, H = look.height;
  std::uint16_t refined = 0;
  for (int blk = 0; blk < 16; ++blk) {
    const int bx = x0 + 4 * (blk % 4), by = y0 + 4 * (blk / 4);
    if (bx >= W || by >= H) continue;
    // The block and its ring; a pair touches it when either end lies inside.
    const int xa = std::max(bx - 1, 0), xb = std::min(bx + 5, W), ya = std::max(by - 1, 0), yb = std::min(by + 5, H);
    const bool edge = Any(look.moving.data(), W, xa, xb, ya, yb) || Any(right, W, std::max(xa - 1, 0), xb, ya, yb) ||
                      Any(down, W, xa, xb, std::max(ya - 1, 0), yb);
    if (edge) refined = static_cast<std::uint16_t>(refined | (1u << blk));
  }
  return refined;
}

}  // namespace eyecatch::render::internal
