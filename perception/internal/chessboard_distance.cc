#include "perception/internal/chessboard_distance.h"

#include <bit>
#include <cstdint>
#include <vector>

namespace eyecatch::perception::internal {

std::vector<std::uint8_t> ChessboardDistance(const std::vector<std::uint8_t>& mask, int w, int h, bool outside_set,
                                             bool complement) {
  std::vector<std::uint8_t> d;
  ChessboardDistance(mask, w, h, outside_set, complement, &d);
  return d;
}

void ChessboardDistance(const std::vector<std::uint8_t>& mask, int w, int h, bool outside_set, bool complement,
                        std::vector<std::uint8_t>* distance) {
  // Bit-parallel: a row's pixels are the bits of 64-bit words, and the set within distance k is the
  // set within k - 1 dilated by the 3x3 square (ORs of shifted rows), so each level costs a few
  // operations per 64 pixels; a pixel is written once, when a level first reaches it.
  const int words = (w + 63) / 64;
  const std::uint64_t last_word = w % 64 == 0 ? ~0ull : (1ull << (w % 64)) - 1;  // valid bits of a row's last word
  std::vector<std::uint8_t>& d = *distance;
  d.resize(static_cast<std::size_t>(w) * h);
  {
    // Through restrict pointers and a local count: byte stores might alias anything, which keeps the
    // loop scalar.
    const std::uint8_t* __restrict in = mask.data();
    std::uint8_t* __restrict out = d.data();
    const std::uint8_t on_set = complement ? kChessboardFar : 0, off_set = complement ? 0 : kChessboardFar;
    const std::size_t n = d.size();  // a byte store may alias the vector's own size
    for (std::size_t i = 0; i < n; ++i) out[i] = in[i] != 0 ? on_set : off_set;
  }
  thread_local std::vector<std::uint64_t> cur, next, col;  // kept across calls, as MeasureCoverage's scratch
  cur.assign(static_cast<std::size_t>(words) * h, 0), next.resize(cur.size()), col.resize(words);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = mask.data() + static_cast<std::size_t>(y) * w;
    for (int k = 0; k < words; ++k) {
      std::uint64_t bits = 0;
      const int n = std::min(64, w - 64 * k);
      int b = 0;
      if constexpr (std::endian::native == std::endian::little) {
        for (; b + 8 <= n; b += 8) bits |= PackBytes8(row + 64 * k + b) << b;
      }
      for (; b < n; ++b) bits |= static_cast<std::uint64_t>(row[64 * k + b] != 0) << b;
      if (complement) bits ^= n == 64 ? ~0ull : (1ull << n) - 1;
      cur[static_cast<std::size_t>(y) * words + k] = bits;
    }
  }
  const std::uint64_t beyond = outside_set ? ~0ull : 0ull;  // what lies past the region's edge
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
}

}  // namespace eyecatch::perception::internal
