#include "render/internal/srgb.h"

#include <cmath>
#include <limits>

#include "core/float_math.h"

namespace eyecatch::render::internal {
namespace {
double Decode(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }
}  // namespace

const SrgbTables& Srgb() {
  static const SrgbTables tables = [] {
    SrgbTables t{};
    // 255 Encode(x) >= c - 1/2  <=>  x >= Decode((c - 1/2) / 255); the least float at or above it.
    double exact[257];
    for (int c = 1; c <= 255; ++c) {
      exact[c] = Decode((c - 0.5) / 255.0);
      float f = static_cast<float>(exact[c]);
      if (static_cast<double>(f) < exact[c]) f = std::nextafter(f, 2.0f);
      t.threshold[c] = f;
    }
    t.threshold[0] = -std::numeric_limits<float>::infinity();
    t.threshold[256] = std::numeric_limits<float>::infinity();
    int c = 0;
    for (int i = 0; i <= SrgbTables::kBins; ++i) {
      const float x = static_cast<float>(i) / SrgbTables::kBins;
      while (c < 255 && x >= t.threshold[c + 1]) ++c;
      t.code[i] = c;
      // The next threshold lies in this bin or beyond it (at most one per bin).
      t.bin_threshold[i] = t.threshold[c + 1];
    }
    return t;
  }();
  return tables;
}

EYECATCH_SIMD_CLONES
void LinearToSrgb8(int n, const float* __restrict linear, std::uint8_t* __restrict code) {
  const SrgbTables& t = Srgb();
  const std::int32_t* __restrict bins = t.code;
  const float* __restrict threshold = t.bin_threshold;
  for (int i = 0; i < n; ++i) {
    const float x = fmath::Clamp(linear[i], 0.0f, 1.0f);  // NaN -> 0 (Clamp's selects fail towards lo)
    const auto b = static_cast<std::int32_t>(x * SrgbTables::kBins);
    code[i] = static_cast<std::uint8_t>(bins[b] + static_cast<std::int32_t>(x >= threshold[b]));
  }
}

float Srgb8ToLinear(std::uint8_t code) { return static_cast<float>(Decode(code / 255.0)); }

}  // namespace eyecatch::render::internal
