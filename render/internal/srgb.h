#pragma once
// Linear -> sRGB 8-bit encoding through a table (exact to the 8-bit output for inputs on a 1/65536
// grid; values are clamped to [0, 1]), and the inverse for readers.

#include <cstdint>

namespace eyecatch::render::internal {

std::uint8_t LinearToSrgb8(float linear);
float Srgb8ToLinear(std::uint8_t code);

}  // namespace eyecatch::render::internal
