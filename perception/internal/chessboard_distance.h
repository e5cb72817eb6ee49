#pragma once
// The chessboard distance transform of a small mask, bit-parallel (internal/edge_coverage.h's band,
// ring and erosion all read it).

#include <cstdint>
#include <cstring>
#include <vector>

namespace eyecatch::perception::internal {

// Chessboard (8-neighbour) distance of every pixel of a w x h mask to the nearest set pixel (0 on
// them), exact up to kChessboardFar - 1 and kChessboardFar beyond (the detector looks no further than
// 4 pixels from an edge); beyond the region counts as unset, or with outside_set as set. Dilating by r
// keeps d <= r; eroding by r keeps the set pixels whose distance to the unset ones (the transform of
// the complement, with beyond the region counting as set, so a blob cut by the region is not shrunk
// there) exceeds r. complement: the transform of the mask's complement (the distance to unset pixels).
inline constexpr std::uint8_t kChessboardFar = 5;
std::vector<std::uint8_t> ChessboardDistance(const std::vector<std::uint8_t>& mask, int w, int h, bool outside_set,
                                             bool complement = false);
// The same into *distance (its storage reused).
void ChessboardDistance(const std::vector<std::uint8_t>& mask, int w, int h, bool outside_set, bool complement,
                        std::vector<std::uint8_t>* distance);

// Bit b: whether byte b of p[0, 8) is nonzero (little-endian). Each byte's top bit is set when it is
// nonzero, and one multiply gathers the eight bits into the top byte (the partial products never
// overlap, so nothing carries).
inline std::uint64_t PackBytes8(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  v |= (v & 0x7f7f7f7f7f7f7f7full) + 0x7f7f7f7f7f7f7f7full;
  return (((v >> 7) & 0x0101010101010101ull) * 0x0102040810204080ull) >> 56;
}

}  // namespace eyecatch::perception::internal
