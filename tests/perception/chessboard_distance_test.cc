// The detector's chessboard distance (bit-parallel, capped) against its definition: the least
// max(|dx|, |dy|) to a set pixel (or, of the complement, to an unset one), with beyond the region set
// or unset, capped at kChessboardFar.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "core/random.h"
#include "perception/internal/chessboard_distance.h"

namespace eyecatch::perception::internal {
namespace {

std::vector<std::uint8_t> ByDefinition(const std::vector<std::uint8_t>& mask, int w, int h, bool outside_set) {
  std::vector<std::uint8_t> d(mask.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int best = kChessboardFar;
      // Beyond the region, set: the nearest outside pixel is one step past the nearest border.
      if (outside_set) best = std::min({best, x + 1, y + 1, w - x, h - y});
      for (int yy = 0; yy < h; ++yy) {
        for (int xx = 0; xx < w; ++xx) {
          if (mask[yy * w + xx]) best = std::min(best, std::max(std::abs(xx - x), std::abs(yy - y)));
        }
      }
      d[y * w + x] = static_cast<std::uint8_t>(best);
    }
  }
  return d;
}

TEST(ChessboardDistance, EqualsTheDefinitionOnRandomMasksAcrossWordBoundaries) {
  // Widths on both sides of the 64-pixel words; densities from a lone pixel to mostly set.
  const int sizes[][2] = {{1, 1}, {5, 3}, {63, 4}, {64, 5}, {65, 7}, {130, 9}, {20, 40}};
  const double densities[] = {0.0, 0.002, 0.02, 0.2, 0.7};
  for (const auto& s : sizes) {
    const int w = s[0], h = s[1];
    for (double density : densities) {
      for (bool outside_set : {false, true}) {
        RandomStream rng(7, StreamPurpose::kTest, {static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h),
                                                   static_cast<std::uint64_t>(density * 1000)});
        // Any nonzero byte is set (rows are packed eight bytes at a time).
        std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h), complement(mask.size());
        for (std::size_t i = 0; i < mask.size(); ++i) {
          mask[i] = rng.Uniform() < density ? static_cast<std::uint8_t>(1 + 254 * rng.Uniform()) : 0;
          complement[i] = !mask[i];
        }
        EXPECT_EQ(ChessboardDistance(mask, w, h, outside_set), ByDefinition(mask, w, h, outside_set))
            << w << " x " << h << ", density " << density << (outside_set ? ", outside set" : "");
        EXPECT_EQ(ChessboardDistance(mask, w, h, outside_set, /*complement=*/true),
                  ByDefinition(complement, w, h, outside_set))
            << "of the complement, " << w << " x " << h << ", density " << density;
      }
    }
  }
}

TEST(ChessboardDistance, OnePixelGrowsSquareRingsUpToTheCap) {
  const int w = 21, h = 21;
  std::vector<std::uint8_t> mask(w * h, 0);
  mask[10 * w + 10] = 1;
  const auto d = ChessboardDistance(mask, w, h, false);
  EXPECT_EQ(d[10 * w + 10], 0);
  EXPECT_EQ(d[10 * w + 13], 3);
  EXPECT_EQ(d[7 * w + 12], 3);   // max(2, 3)
  EXPECT_EQ(d[6 * w + 7], 4);   // max(3, 4): the last exact level
  EXPECT_EQ(d[5 * w + 12], kChessboardFar);  // 5 away: the cap
  EXPECT_EQ(d[0 * w + 0], kChessboardFar);  // 10 away: beyond the cap
}

}  // namespace
}  // namespace eyecatch::perception::internal
