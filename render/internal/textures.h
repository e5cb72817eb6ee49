#pragma once
// Procedural albedo of the static world, evaluated at the hit point: a ground of 1 m tiles with fine
// grain, walls of brick courses, so the background is never flat (the detector must cope with edges),
// and the sky's radiance by direction. The random parts are value noise over an integer lattice whose
// values are hashes (core/float_math.h). Written without branches or table reads, so that the shading
// kernel's loop over a packet vectorises with them inlined. Sizes are at world.texture_scale 1: shading
// passes the hit point divided by the scale and multiplies the albedo by world.ground_color or
// world.wall_color.

#include <algorithm>
#include <cstdint>

#include "core/float_math.h"

namespace eyecatch::render::internal {

// The lattice value at integer point (i, j) of layer `salt`, in [0, 1): a hash, not a table, so a
// vectorised caller needs no gathers. The pattern repeats every 65536 cells.
inline float LatticeAt(std::int32_t i, std::int32_t j, std::uint32_t salt) {
  const std::uint32_t key = (static_cast<std::uint32_t>(i) & 0xffffu) | (static_cast<std::uint32_t>(j) << 16);
  return fmath::ToUnit(fmath::Hash32(key ^ salt));
}

// floor for |x| < 2^31, branch-free.
inline float Floor(float x) {
  const float t = static_cast<float>(static_cast<std::int32_t>(x));
  return fmath::Select(t > x, t - 1.0f, t);
}

// Value noise: lattice values smoothly interpolated.
inline float ValueNoise(float x, float y, std::uint32_t salt) {
  const float fx = Floor(x), fy = Floor(y);
  const auto i = static_cast<std::int32_t>(fx), j = static_cast<std::int32_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = LatticeAt(i, j, salt), b = LatticeAt(i + 1, j, salt);
  const float c = LatticeAt(i, j + 1, salt), d = LatticeAt(i + 1, j + 1, salt);
  const float ab = a + (b - a) * tx, cd = c + (d - c) * tx;
  return ab + (cd - ab) * ty;
}

// Ground at (x, y): dark and light 1 m tiles with a grain of 9 cells per metre.
inline void GroundAlbedo(float x, float y, float* r, float* g, float* b) {
  const bool dark = ((static_cast<std::int32_t>(Floor(x)) + static_cast<std::int32_t>(Floor(y))) & 1) != 0;
  const float grain = 0.75f + 0.5f * ValueNoise(x * 9.0f, y * 9.0f, 0x0b5e11u);
  *r = fmath::Select(dark, 0.16f, 0.24f) * grain;
  *g = fmath::Select(dark, 0.19f, 0.27f) * grain;
  *b = fmath::Select(dark, 0.13f, 0.19f) * grain;
}

// Bricks 0.5 x 0.25 m in courses offset by half a brick, with mortar joints. `along` is the
// coordinate along the wall (y for the back wall, x for the side walls); each wall has its own
// lattice layer.
inline void WallAlbedo(float along, float z, std::int32_t wall_index, float* r, float* g, float* b) {
  const float course = z * 4.0f;
  const float row = Floor(course);
  const auto irow = static_cast<std::int32_t>(row);
  const float s = along * 2.0f + 0.5f * static_cast<float>(irow & 1);
  const float brick = Floor(s);
  const bool mortar = (course - row < 0.08f) | (s - brick < 0.04f);
  const float tone = 0.8f + 0.4f * LatticeAt(static_cast<std::int32_t>(brick), irow,
                                             0x3a11u + 0x9e3779b9u * static_cast<std::uint32_t>(wall_index));
  *r = fmath::Select(mortar, 0.50f, 0.40f * tone);
  *g = fmath::Select(mortar, 0.50f, 0.30f * tone);
  *b = fmath::Select(mortar, 0.48f, 0.26f * tone);
}

// The sky: a gradient from the horizon to the zenith (dz is the unit direction's z).
inline void SkyRadiance(float dz, float* r, float* g, float* b) {
  const float up = fmath::Clamp(dz, 0.0f, 1.0f);
  *r = 0.70f * (1.0f - up) + 0.30f * up;
  *g = 0.78f * (1.0f - up) + 0.45f * up;
  *b = 0.90f * (1.0f - up) + 0.78f * up;
}

}  // namespace eyecatch::render::internal
