#pragma once
// Linear -> sRGB 8-bit encoding, exactly round(255 Encode(x)) for every float x (clamped to [0, 1]):
// a 4096-bin table gives the code at the bin's start and the 8-bit thresholds (the least float that
// rounds up to each code) correct it within the bin, which holds at most one threshold (sRGB's
// steepest slope is 12.92, 0.8 codes per bin). Both tables fit in L1, which a 64k-entry one did not.

#include <cstdint>

namespace eyecatch::render::internal {

struct SrgbTables {
  static constexpr int kBins = 4096;
  std::int32_t code[kBins + 1];  // the code at the bin's start (32-bit, so that a vectorised loop gathers it)
  float bin_threshold[kBins + 1];  // the one threshold inside the bin, or +inf
  float threshold[257];          // threshold[c]: least float encoded as c (c = 1..255); threshold[256] = +inf
};
const SrgbTables& Srgb();

inline std::uint8_t LinearToSrgb8(const SrgbTables& t, float linear) {
  // Branch-free: NaN and values <= 0 give 0, values >= 1 give 255 (threshold[256] is +inf).
  const float x = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f;
  const int i = static_cast<int>(x * SrgbTables::kBins);
  return static_cast<std::uint8_t>(t.code[i] + (x >= t.bin_threshold[i]));
}
inline std::uint8_t LinearToSrgb8(float linear) { return LinearToSrgb8(Srgb(), linear); }
// n values at once (a vectorised loop).
void LinearToSrgb8(int n, const float* linear, std::uint8_t* code);
float Srgb8ToLinear(std::uint8_t code);

}  // namespace eyecatch::render::internal
