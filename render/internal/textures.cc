#include "render/internal/textures.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/random.h"

namespace eyecatch::render::internal {
namespace {

// Value noise on an integer lattice: a deterministic hash per lattice point, smoothly interpolated.
float LatticeValue(std::int64_t i, std::int64_t j, std::uint64_t salt) {
  return static_cast<float>(Mix64(HashKey(salt, {static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j)})) >> 40) *
         0x1.0p-24f;
}

float ValueNoise(float x, float y, std::uint64_t salt) {
  const float fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const float a = LatticeValue(i, j, salt), b = LatticeValue(i + 1, j, salt);
  const float c = LatticeValue(i, j + 1, salt), d = LatticeValue(i + 1, j + 1, salt);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

}  // namespace

Eigen::Vector3f GroundAlbedo(const Eigen::Vector3f& p) {
  const bool dark = (static_cast<int>(std::floor(p.x())) + static_cast<int>(std::floor(p.y()))) & 1;
  const float grain = 0.75f + 0.5f * ValueNoise(p.x() * 9.0f, p.y() * 9.0f, 11);
  const Eigen::Vector3f base = dark ? Eigen::Vector3f(0.16f, 0.19f, 0.13f) : Eigen::Vector3f(0.24f, 0.27f, 0.19f);
  return base * grain;
}

Eigen::Vector3f WallAlbedo(const Eigen::Vector3f& p, int wall_index) {
  // Horizontal coordinate along the wall: y for the back wall, x for the side walls.
  const float s = wall_index == 0 ? p.y() : p.x();
  const float course = p.z() / 0.25f;
  const float row = std::floor(course);
  const float along = s / 0.5f + 0.5f * (static_cast<int>(row) & 1);
  const float mortar_v = course - row, mortar_h = along - std::floor(along);
  if (mortar_v < 0.08f || mortar_h < 0.04f) return {0.50f, 0.50f, 0.48f};
  const float tone = 0.8f + 0.4f * LatticeValue(static_cast<std::int64_t>(std::floor(along)),
                                                static_cast<std::int64_t>(row), 23 + wall_index);
  return Eigen::Vector3f(0.40f, 0.30f, 0.26f) * tone;
}

Eigen::Vector3f SkyRadiance(const Eigen::Vector3f& d) {
  const float up = std::clamp(d.z(), 0.0f, 1.0f);
  return Eigen::Vector3f(0.70f, 0.78f, 0.90f) * (1.0f - up) + Eigen::Vector3f(0.30f, 0.45f, 0.78f) * up;
}

}  // namespace eyecatch::render::internal
