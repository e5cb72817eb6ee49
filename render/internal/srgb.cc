#include "render/internal/srgb.h"

#include <array>
#include <cmath>

namespace eyecatch::render::internal {
namespace {
constexpr int kTableSize = 1 << 16;

double Encode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

const std::array<std::uint8_t, kTableSize + 1>& Table() {
  static const auto table = [] {
    std::array<std::uint8_t, kTableSize + 1> t{};
    for (int i = 0; i <= kTableSize; ++i) {
      t[i] = static_cast<std::uint8_t>(std::lround(255.0 * Encode(static_cast<double>(i) / kTableSize)));
    }
    return t;
  }();
  return table;
}
}  // namespace

std::uint8_t LinearToSrgb8(float linear) {
  if (!(linear > 0.0f)) return 0;
  if (linear >= 1.0f) return 255;
  return Table()[static_cast<int>(linear * kTableSize + 0.5f)];
}

float Srgb8ToLinear(std::uint8_t code) {
  const double s = code / 255.0;
  return static_cast<float>(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
}

}  // namespace eyecatch::render::internal
