#pragma once
// Shading of one 16-wide packet after its primary rays were traced: for each lane, the hit point, the
// exact normal of the analytic shape the hit triangle tessellates (at the lane's time, for moving
// shapes), the albedo (textures for ground and walls), the ambient and the sun's terms, and the shadow
// ray towards the sun; misses see the sky. Lambert:
//   L = albedo (ambient + sun max(0, n . l) V),   V = 1 unless the shadow ray is occluded.
// Two steps: the lanes' shape parameters are fetched (broadcast when every hit lane hit the same shape
// at the same keyframe segment, the common case; gathered lane by lane otherwise), then one
// branch-free loop over the lanes (core/float_math.h) shades them, structure of arrays in and out, so
// that it vectorises (16 lanes in one AVX-512 register). The tables are per frame, from SceneGeometry.

#include <cstdint>

namespace eyecatch::render::internal {

inline constexpr int kPacketLanes = 16;

// The per-frame shape tables, structure of arrays. Shape s at keyframe k is at index s * keys + k
// (keys >= 2: still shapes repeat their one pose). kind: 0 plane (normal in a), 1 sphere or capsule
// (axis a-b, equal for spheres). texture: 0 none (albedo), 1 ground, 2 wall (the texture times albedo).
// moving: 1 when the
// shape's keyframes differ in this exposure.
struct ShadeTables {
  int keys = 2;
  const float *ax, *ay, *az, *bx, *by, *bz;   // by shape and keyframe
  const std::int32_t *kind, *texture, *wall, *moving;  // by shape
  const float *albedo_r, *albedo_g, *albedo_b, *offset;
  float sun_x, sun_y, sun_z, sun, ambient;
  // The ground and wall textures are evaluated at the hit point times this (1 / world.texture_scale);
  // their albedo is then multiplied by the shape's albedo (world.ground_color, world.wall_color).
  float texture_frequency = 1.0f;
};

// One packet: rays (origin, direction, time), hit distance and shape index (-1: no hit or inactive),
// with the least shape index over the lanes that hit (INT32_MAX if none) and the greatest over all.
struct ShadeIn {
  const float *ox, *oy, *oz, *dx, *dy, *dz, *tau, *t;
  const std::int32_t* shape;
  std::int32_t lo, hi;
};

// lit: what the lane gets whatever the shadow ray finds (ambient, or the sky); direct: what the sun adds
// when the shadow ray is unoccluded; the shadow ray's origin (direction: towards the sun) and whether
// the lane casts one (-1) or not (0).
struct alignas(64) ShadeOut {
  float lit_r[kPacketLanes], lit_g[kPacketLanes], lit_b[kPacketLanes];
  float direct_r[kPacketLanes], direct_g[kPacketLanes], direct_b[kPacketLanes];
  float sx[kPacketLanes], sy[kPacketLanes], sz[kPacketLanes];
  std::int32_t shadow[kPacketLanes];
};

void ShadePacket(const ShadeTables& tables, const ShadeIn& in, ShadeOut* out);

}  // namespace eyecatch::render::internal
