#include "render/internal/shading.h"

#include <algorithm>
#include <cmath>

#include "core/float_math.h"
#include "render/internal/textures.h"

namespace eyecatch::render::internal {
namespace {

// Each lane's shape at its time: axis (or normal) a-b interpolated between keyframes, and the shape's
// constants.
struct alignas(64) LaneShapes {
  float ax[kPacketLanes], ay[kPacketLanes], az[kPacketLanes], bx[kPacketLanes], by[kPacketLanes], bz[kPacketLanes];
  float albedo_r[kPacketLanes], albedo_g[kPacketLanes], albedo_b[kPacketLanes], offset[kPacketLanes];
  std::int32_t kind[kPacketLanes], texture[kPacketLanes], wall[kPacketLanes];
};

// The keyframe segment of time tau and the fraction within it, as Embree moves its instances.
inline std::int32_t Segment(float tau, int keys, float* f) {
  const float x = tau * static_cast<float>(keys - 1);
  const auto k = fmath::SelectInt(static_cast<std::int32_t>(x) < keys - 2, static_cast<std::int32_t>(x), keys - 2);
  *f = x - static_cast<float>(k);
  return k;
}

// Every lane hit shape s within segment k: scalars broadcast, no gathers.
EYECATCH_SIMD_CLONES
void FetchUniform(const ShadeTables& T, std::int32_t s, std::int32_t k, const float* __restrict tau,
                  LaneShapes* __restrict out) {
  const std::int32_t i0 = s * T.keys + k, i1 = i0 + 1;
  const float ax0 = T.ax[i0], ay0 = T.ay[i0], az0 = T.az[i0], bx0 = T.bx[i0], by0 = T.by[i0], bz0 = T.bz[i0];
  const float dax = T.ax[i1] - ax0, day = T.ay[i1] - ay0, daz = T.az[i1] - az0;
  const float dbx = T.bx[i1] - bx0, dby = T.by[i1] - by0, dbz = T.bz[i1] - bz0;
  const float ar = T.albedo_r[s], ag = T.albedo_g[s], ab = T.albedo_b[s], off = T.offset[s];
  const std::int32_t kind = T.kind[s], texture = T.texture[s], wall = T.wall[s];
  const float base = static_cast<float>(k), scale = static_cast<float>(T.keys - 1);
  for (int l = 0; l < kPacketLanes; ++l) {
    const float f = tau[l] * scale - base;
    out->ax[l] = ax0 + f * dax, out->ay[l] = ay0 + f * day, out->az[l] = az0 + f * daz;
    out->bx[l] = bx0 + f * dbx, out->by[l] = by0 + f * dby, out->bz[l] = bz0 + f * dbz;
    out->albedo_r[l] = ar, out->albedo_g[l] = ag, out->albedo_b[l] = ab, out->offset[l] = off;
    out->kind[l] = kind, out->texture[l] = texture, out->wall[l] = wall;
  }
}

// Lanes hit different shapes or segments: gathered lane by lane.
EYECATCH_SIMD_CLONES
void FetchLanes(const ShadeTables& T, const std::int32_t* __restrict shape, const float* __restrict tau,
                LaneShapes* __restrict out) {
  const float *__restrict ax = T.ax, *__restrict ay = T.ay, *__restrict az = T.az;
  const float *__restrict bx = T.bx, *__restrict by = T.by, *__restrict bz = T.bz;
  const float *__restrict alb_r = T.albedo_r, *__restrict alb_g = T.albedo_g, *__restrict alb_b = T.albedo_b;
  const float* __restrict offset = T.offset;
  const std::int32_t *__restrict kind = T.kind, *__restrict texture = T.texture, *__restrict wall = T.wall;
  const int keys = T.keys;
  // The gathers read the tables, the stores write this packet's lanes: no lane depends on another.
#if defined(__clang__)
#pragma clang loop vectorize(assume_safety)
#else
#pragma GCC ivdep
#endif
  for (int l = 0; l < kPacketLanes; ++l) {
    const std::int32_t s = fmath::SelectInt(shape[l] >= 0, shape[l], 0);
    float f;
    const std::int32_t k = Segment(tau[l], keys, &f);
    const std::int32_t i0 = s * keys + k, i1 = i0 + 1;
    out->ax[l] = ax[i0] + f * (ax[i1] - ax[i0]);
    out->ay[l] = ay[i0] + f * (ay[i1] - ay[i0]);
    out->az[l] = az[i0] + f * (az[i1] - az[i0]);
    out->bx[l] = bx[i0] + f * (bx[i1] - bx[i0]);
    out->by[l] = by[i0] + f * (by[i1] - by[i0]);
    out->bz[l] = bz[i0] + f * (bz[i1] - bz[i0]);
    out->albedo_r[l] = alb_r[s], out->albedo_g[l] = alb_g[s], out->albedo_b[l] = alb_b[s];
    out->offset[l] = offset[s];
    out->kind[l] = kind[s], out->texture[l] = texture[s], out->wall[l] = wall[s];
  }
}

// The shading loop, specialised on what the packet holds: kKind 0 plane, 1 round, 2 either;
// kTexture 0 none, 1 ground, 2 wall, 3 any. A uniform packet computes only its own case.
enum { kPlane = 0, kRound = 1, kAnyKind = 2 };
enum { kNone = 0, kGround = 1, kWall = 2, kAnyTexture = 3 };

template <int kKind, int kTexture>
[[gnu::always_inline]] inline void ShadeBody(const ShadeTables& T, const LaneShapes* __restrict S,
                                             const float* __restrict ox, const float* __restrict oy,
                                             const float* __restrict oz, const float* __restrict dx,
                                             const float* __restrict dy, const float* __restrict dz,
                                             const float* __restrict tt, const std::int32_t* __restrict shape,
                                             ShadeOut* __restrict out) {
  const float sun_x = T.sun_x, sun_y = T.sun_y, sun_z = T.sun_z, sun = T.sun, ambient = T.ambient;
  const float freq = T.texture_frequency;
  for (int l = 0; l < kPacketLanes; ++l) {
    const bool hit = shape[l] >= 0;
    const float t = fmath::Select(hit, tt[l], 0.0f);
    const float px = ox[l] + t * dx[l], py = oy[l] + t * dy[l], pz = oz[l] + t * dz[l];
    const float ax = S->ax[l], ay = S->ay[l], az = S->az[l];
    float nx = ax, ny = ay, nz = az;  // a plane's normal
    if constexpr (kKind != kPlane) {
      // Round shapes: the normal points from the closest point of the axis to the hit.
      const float abx = S->bx[l] - ax, aby = S->by[l] - ay, abz = S->bz[l] - az;
      const float len2 = abx * abx + aby * aby + abz * abz;
      const float u = fmath::Clamp(
          ((px - ax) * abx + (py - ay) * aby + (pz - az) * abz) / fmath::Max(len2, 1e-30f), 0.0f, 1.0f);
      const float rx = px - (ax + u * abx), ry = py - (ay + u * aby), rz = pz - (az + u * abz);
      const float inv = 1.0f / std::sqrt(rx * rx + ry * ry + rz * rz + 1e-30f);
      if constexpr (kKind == kRound) {
        nx = rx * inv, ny = ry * inv, nz = rz * inv;
      } else {
        const bool plane = S->kind[l] == 0;
        nx = fmath::Select(plane, ax, rx * inv);
        ny = fmath::Select(plane, ay, ry * inv);
        nz = fmath::Select(plane, az, rz * inv);
      }
    }
    const bool behind = nx * dx[l] + ny * dy[l] + nz * dz[l] > 0.0f;  // a wall seen from outside the room
    nx = fmath::FlipSign(behind, nx), ny = fmath::FlipSign(behind, ny), nz = fmath::FlipSign(behind, nz);
    // A textured shape's albedo multiplies its texture (1 and a frequency of 1 by default: exact).
    float ar = S->albedo_r[l], ag = S->albedo_g[l], ab = S->albedo_b[l];
    const float qx = px * freq, qy = py * freq, qz = pz * freq;
    if constexpr (kTexture == kGround) {
      float tr, tg, tb;
      GroundAlbedo(qx, qy, &tr, &tg, &tb);
      ar *= tr, ag *= tg, ab *= tb;
    } else if constexpr (kTexture == kWall) {
      const std::int32_t wall = S->wall[l];
      float tr, tg, tb;
      WallAlbedo(fmath::Select(wall == 0, qy, qx), qz, wall, &tr, &tg, &tb);
      ar *= tr, ag *= tg, ab *= tb;
    } else if constexpr (kTexture == kAnyTexture) {
      float gr, gg, gb, wr, wg, wb;
      GroundAlbedo(qx, qy, &gr, &gg, &gb);
      const std::int32_t wall = S->wall[l];
      WallAlbedo(fmath::Select(wall == 0, qy, qx), qz, wall, &wr, &wg, &wb);
      const std::int32_t tex = S->texture[l];
      ar *= fmath::Select(tex == kGround, gr, fmath::Select(tex == kWall, wr, 1.0f));
      ag *= fmath::Select(tex == kGround, gg, fmath::Select(tex == kWall, wg, 1.0f));
      ab *= fmath::Select(tex == kGround, gb, fmath::Select(tex == kWall, wb, 1.0f));
    }
    float sr, sg, sb;
    SkyRadiance(dz[l], &sr, &sg, &sb);
    out->lit_r[l] = fmath::Select(hit, ar * ambient, sr);
    out->lit_g[l] = fmath::Select(hit, ag * ambient, sg);
    out->lit_b[l] = fmath::Select(hit, ab * ambient, sb);
    const float c = nx * sun_x + ny * sun_y + nz * sun_z;
    const bool lit = hit & (c > 0.0f) & (sun > 0.0f);
    const float e = sun * c;
    out->direct_r[l] = fmath::Select(lit, ar * e, 0.0f);
    out->direct_g[l] = fmath::Select(lit, ag * e, 0.0f);
    out->direct_b[l] = fmath::Select(lit, ab * e, 0.0f);
    // The shadow ray starts above the facets' sag below the analytic surface (see SceneGeometry).
    const float o = S->offset[l];
    out->sx[l] = px + o * nx;
    out->sy[l] = py + o * ny;
    out->sz[l] = pz + o * nz;
    out->shadow[l] = -static_cast<std::int32_t>(lit);
  }
}

#define EYECATCH_SHADE_KERNEL(name, kind, texture)                                                                  \
  EYECATCH_SIMD_CLONES                                                                                             \
  void name(const ShadeTables& T, const LaneShapes* S, const float* ox, const float* oy, const float* oz,           \
            const float* dx, const float* dy, const float* dz, const float* tt, const std::int32_t* shape,          \
            ShadeOut* out) {                                                                                       \
    ShadeBody<kind, texture>(T, S, ox, oy, oz, dx, dy, dz, tt, shape, out);                                        \
  }
EYECATCH_SHADE_KERNEL(ShadeGround, kPlane, kGround)
EYECATCH_SHADE_KERNEL(ShadeWall, kPlane, kWall)
EYECATCH_SHADE_KERNEL(ShadeRound, kRound, kNone)
EYECATCH_SHADE_KERNEL(ShadeAny, kAnyKind, kAnyTexture)
#undef EYECATCH_SHADE_KERNEL

// Only sky: every lane missed (no shadow rays: the shadow origins are left unset).
EYECATCH_SIMD_CLONES
void ShadeSky(const float* __restrict dz, ShadeOut* __restrict out) {
  for (int l = 0; l < kPacketLanes; ++l) {
    SkyRadiance(dz[l], &out->lit_r[l], &out->lit_g[l], &out->lit_b[l]);
    out->direct_r[l] = out->direct_g[l] = out->direct_b[l] = 0.0f;
    out->shadow[l] = 0;
  }
}

}  // namespace

EYECATCH_SIMD_CLONES
void ShadePacket(const ShadeTables& tables, const ShadeIn& in, ShadeOut* out) {
  // One shape and one keyframe segment for every lane that hit something? (Lanes that hit nothing
  // have shape -1.)
  const std::int32_t lo = in.lo, hi = in.hi;
  const std::int32_t s = hi;
  bool uniform = hi < 0 || lo == hi;
  // A moving shape is uniform only if its lanes share a keyframe segment too; a still one repeats its
  // pose, so any segment gives it.
  std::int32_t k = 0;
  if (uniform && s >= 0 && tables.moving[s]) {
    std::int32_t klo = 0x7fffffff, khi = 0;
    for (int l = 0; l < kPacketLanes; ++l) {
      float f;
      const std::int32_t kl = Segment(in.tau[l], tables.keys, &f);
      klo = std::min(klo, fmath::SelectInt(in.shape[l] < 0, 0x7fffffff, kl));
      khi = std::max(khi, fmath::SelectInt(in.shape[l] < 0, 0, kl));
    }
    uniform = klo == khi;
    k = khi;
  }
  if (uniform && s < 0) {
    ShadeSky(in.dz, out);
    return;
  }
  LaneShapes shapes;
  const auto* d = &shapes;
  if (!uniform) {
    FetchLanes(tables, in.shape, in.tau, &shapes);
    ShadeAny(tables, d, in.ox, in.oy, in.oz, in.dx, in.dy, in.dz, in.t, in.shape, out);
    return;
  }
  FetchUniform(tables, s, k, in.tau, &shapes);
  const bool plane = tables.kind[s] == 0;
  const std::int32_t texture = tables.texture[s];
  if (plane && texture == kGround) {
    ShadeGround(tables, d, in.ox, in.oy, in.oz, in.dx, in.dy, in.dz, in.t, in.shape, out);
  } else if (plane && texture == kWall) {
    ShadeWall(tables, d, in.ox, in.oy, in.oz, in.dx, in.dy, in.dz, in.t, in.shape, out);
  } else if (!plane && texture == kNone) {
    ShadeRound(tables, d, in.ox, in.oy, in.oz, in.dx, in.dy, in.dz, in.t, in.shape, out);
  } else {
    ShadeAny(tables, d, in.ox, in.oy, in.oz, in.dx, in.dy, in.dz, in.t, in.shape, out);
  }
}

}  // namespace eyecatch::render::internal
