#include "render/internal/tile_renderer.h"

#include <algorithm>
#include <limits>

#include "core/float_math.h"
#include "render/internal/srgb.h"

namespace eyecatch::render::internal {
namespace {

constexpr int kTilePixels = kTile * kTile;
constexpr int kPackets = kTilePixels / kLanes;
constexpr int kGroup = 4;  // sample passes whose rays are made in one batch (amortises the batch calls)
constexpr int kBatch = kTilePixels * kGroup;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Pixel of lane i of a tile: packet i / 16 is a 4 x 4 block (blocks row by row), lanes row by row
// within it.
constexpr int kBlocksX = kTile / 4;
constexpr int LaneX(int i) { return 4 * ((i / kLanes) % kBlocksX) + (i % kLanes) % 4; }
constexpr int LaneY(int i) { return 4 * ((i / kLanes) / kBlocksX) + (i % kLanes) / 4; }
constexpr int LaneOf(int x, int y) { return ((y / 4) * kBlocksX + x / 4) * kLanes + (y % 4) * 4 + x % 4; }

// Up to kGroup passes of rays over a tile, structure of arrays, lane order, pass after pass.
struct alignas(64) TileRays {
  float ox[kBatch], oy[kBatch], oz[kBatch], dx[kBatch], dy[kBatch], dz[kBatch], tau[kBatch];
};
struct alignas(64) TileSums {
  float r[kTilePixels] = {}, g[kTilePixels] = {}, b[kTilePixels] = {};
};

// Sets up an Embree packet; the renderer and the baseline both go through it.
[[gnu::always_inline]] inline void FillRays(const float* ox, const float* oy, const float* oz, const float* dx,
                                            const float* dy, const float* dz, const float* time, unsigned mask,
                                            RTCRay16* ray) {
  for (int l = 0; l < kLanes; ++l) {
    ray->org_x[l] = ox[l], ray->org_y[l] = oy[l], ray->org_z[l] = oz[l];
    ray->dir_x[l] = dx[l], ray->dir_y[l] = dy[l], ray->dir_z[l] = dz[l];
    ray->tnear[l] = 0.0f;
    ray->tfar[l] = kInf;
    ray->time[l] = time[l];
    ray->mask[l] = mask;
    ray->id[l] = static_cast<unsigned>(l);
    ray->flags[l] = 0;
  }
}
[[gnu::always_inline]] inline void ClearHits(RTCHit16* hit) {
  for (int l = 0; l < kLanes; ++l) hit->geomID[l] = hit->instID[0][l] = RTC_INVALID_GEOMETRY_ID;
}

void Record(std::vector<PacketRecord>* record, const float* ox, const float* oy, const float* oz, const float* dx,
            const float* dy, const float* dz, const float* time, const int* valid, bool shadow) {
  PacketRecord& r = record->emplace_back();
  std::copy_n(ox, kLanes, r.rays.ox), std::copy_n(oy, kLanes, r.rays.oy), std::copy_n(oz, kLanes, r.rays.oz);
  std::copy_n(dx, kLanes, r.rays.dx), std::copy_n(dy, kLanes, r.rays.dy), std::copy_n(dz, kLanes, r.rays.dz);
  std::copy_n(time, kLanes, r.rays.time);
  for (int l = 0; l < kLanes; ++l) r.valid |= static_cast<std::uint16_t>(valid[l] != 0) << l;
  r.shadow = shadow;
}

// Rays for `samples` passes over the tile's pixels (centres px, py; jitter jx, jy; times tau).
void CameraRays(const FrameJob& job, int samples, const float* px, const float* py, const float* jx, const float* jy,
                const float* tau, TileRays* rays) {
  alignas(64) float cx[kBatch], cy[kBatch], cz[kBatch];
  const int n = samples * kTilePixels;
  std::copy_n(tau, n, rays->tau);
  job.camera->PixelSamplesToRaysSoA(kTilePixels, samples, px, py, jx, jy, cx, cy, cz);
  job.path->ToWorld(std::span<const float>(rays->tau, static_cast<std::size_t>(n)), cx, cy, cz, rays->ox, rays->oy,
                    rays->oz, rays->dx, rays->dy, rays->dz);
}

// Traces and shades packet p of the batch; adds each lane's radiance to the tile's sums.
[[gnu::always_inline]] inline void TracePacket(const FrameJob& job, int p, const TileRays& r, const int* valid,
                                               TileSums* sums, std::vector<PacketRecord>* record) {
  const int base = p * kLanes, pixel_base = (p % kPackets) * kLanes;
  const float *ox = r.ox + base, *oy = r.oy + base, *oz = r.oz + base;
  const float *dx = r.dx + base, *dy = r.dy + base, *dz = r.dz + base, *tau = r.tau + base;
  alignas(64) RTCRayHit16 rh;
  FillRays(ox, oy, oz, dx, dy, dz, tau, job.mask, &rh.ray);
  ClearHits(&rh.hit);
  if (record) Record(record, ox, oy, oz, dx, dy, dz, tau, valid, false);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, job.geometry->scene(), &ctx, &rh);

  alignas(64) std::int32_t shape[kLanes];
  std::int32_t lo = std::numeric_limits<std::int32_t>::max(), hi = -1;
  for (int l = 0; l < kLanes; ++l) {
    const bool hit = valid[l] != 0 && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    const std::int32_t s = hit ? job.geometry->ShapeIndex(rh.hit.instID[0][l], rh.hit.geomID[l]) : -1;
    shape[l] = s;
    lo = hit ? std::min(lo, s) : lo;
    hi = std::max(hi, s);
  }
  ShadeOut out;
  ShadePacket(job.tables, {ox, oy, oz, dx, dy, dz, tau, rh.ray.tfar, shape, lo, hi}, &out);
  int any_shadow = 0;
  for (int l = 0; l < kLanes; ++l) any_shadow |= out.shadow[l];
  alignas(64) RTCRay16 shadow;
  if (any_shadow != 0) {
    FillRays(out.sx, out.sy, out.sz, job.sun_x, job.sun_y, job.sun_z, tau, job.mask, &shadow);
    if (record) Record(record, out.sx, out.sy, out.sz, job.sun_x, job.sun_y, job.sun_z, tau, out.shadow, true);
    // Incoherent on purpose: Embree 3.13.5's coherent occlusion path for 16-wide packets is
    // pathologically slow here (it appeared to hang); the default traversal is fast.
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    rtcOccluded16(out.shadow, job.geometry->scene(), &sctx, &shadow);
  } else {
    for (int l = 0; l < kLanes; ++l) shadow.tfar[l] = -kInf;
  }
  float* __restrict sr = sums->r + pixel_base;
  float* __restrict sg = sums->g + pixel_base;
  float* __restrict sb = sums->b + pixel_base;
  for (int l = 0; l < kLanes; ++l) {
    // The shadow ray's tfar is -inf when occluded (or when there was none: direct is 0 then).
    const bool sunlit = shadow.tfar[l] >= 0.0f;
    sr[l] += out.lit_r[l] + fmath::Select(sunlit, out.direct_r[l], 0.0f);
    sg[l] += out.lit_g[l] + fmath::Select(sunlit, out.direct_g[l], 0.0f);
    sb[l] += out.lit_b[l] + fmath::Select(sunlit, out.direct_b[l], 0.0f);
  }
}

}  // namespace

EYECATCH_SIMD_CLONES
void RenderTile(const FrameJob& job, int tile) {
  const int x0 = (tile % job.tiles_x) * kTile, y0 = (tile / job.tiles_x) * kTile;
  // Pixel centres in lane order; jitter and times for each pass of a group.
  alignas(64) float px[kTilePixels], py[kTilePixels], jx[kBatch], jy[kBatch], tau[kBatch];
  alignas(64) std::uint32_t pixel[kTilePixels], key[kTilePixels];
  static_assert(LaneOf(LaneX(21), LaneY(21)) == 21 && LaneOf(LaneX(kTilePixels - 7), LaneY(kTilePixels - 7)) ==
                    kTilePixels - 7, "lane layout");
  alignas(64) float rotation[kTilePixels];
  bool inside[kTilePixels];
  const int width = job.width, height = job.height;
  for (int i = 0; i < kTilePixels; ++i) {
    const int x = x0 + LaneX(i), y = y0 + LaneY(i);
    inside[i] = (x < width) & (y < height);
    pixel[i] = static_cast<std::uint32_t>(fmath::SelectInt(inside[i], y * width + x, 0));
    px[i] = static_cast<float>(x);
    py[i] = static_cast<float>(y);
  }
  if (!job.all_valid) {
    for (int i = 0; i < kTilePixels; ++i) {
      inside[i] = inside[i] && job.camera->IsValidPixel({px[i], py[i]});
      if (!inside[i]) pixel[i] = 0;
    }
  }
  alignas(64) int valid[kPackets][kLanes];
  bool any[kPackets];
  for (int p = 0; p < kPackets; ++p) {
    any[p] = false;
    for (int l = 0; l < kLanes; ++l) {
      valid[p][l] = inside[p * kLanes + l] ? -1 : 0;
      any[p] = any[p] || inside[p * kLanes + l];
    }
  }
  const PixelSampler& sampler = *job.sampler;
  sampler.PixelKeys(pixel, key, rotation);
  const int spp = sampler.samples_per_pixel();
  std::vector<PacketRecord>* record = job.record ? &(*job.record)[tile] : nullptr;
  TileSums sums;
  TileRays rays;
  for (int s0 = 0; s0 < spp; s0 += kGroup) {
    const int group = std::min(kGroup, spp - s0);
    for (int g = 0; g < group; ++g) {
      const int o = g * kTilePixels;
      sampler.Generate(s0 + g, key, rotation, {jx + o, kTilePixels}, {jy + o, kTilePixels}, {tau + o, kTilePixels});
    }
    CameraRays(job, group, px, py, jx, jy, tau, &rays);
    for (int g = 0; g < group; ++g) {
      for (int p = 0; p < kPackets; ++p) {
        if (any[p]) TracePacket(job, g * kPackets + p, rays, valid[p], &sums, record);
      }
    }
  }
  // The mean, the sensor's noise, sRGB codes, then the tile's rows into the image.
  const float inv_spp = 1.0f / static_cast<float>(spp);
  alignas(64) float mean[3][kTilePixels];
  for (int i = 0; i < kTilePixels; ++i) {
    mean[0][i] = sums.r[i] * inv_spp, mean[1][i] = sums.g[i] * inv_spp, mean[2][i] = sums.b[i] * inv_spp;
  }
  if (job.noise.enabled()) {
    for (int i = 0; i < kTilePixels; ++i) {
      if (!inside[i]) continue;
      float c[3] = {mean[0][i], mean[1][i], mean[2][i]};
      ApplySensorNoise(job.noise, job.seed, job.frame_index, pixel[i], c);
      mean[0][i] = c[0], mean[1][i] = c[1], mean[2][i] = c[2];
    }
  }
  alignas(64) std::uint8_t code[3][kTilePixels];
  LinearToSrgb8(3 * kTilePixels, mean[0], code[0]);
  for (int i = 0; i < kTilePixels; ++i) {
    if (!inside[i]) code[0][i] = code[1][i] = code[2][i] = 0;
  }
  Frame& frame = *job.frame;
  for (int ty = 0; ty < kTile && y0 + ty < job.height; ++ty) {
    std::uint8_t* row = &frame.rgb.at(x0, y0 + ty, 0);
    for (int tx = 0; tx < kTile && x0 + tx < job.width; ++tx) {
      const int i = LaneOf(tx, ty);
      row[3 * tx + 0] = code[0][i], row[3 * tx + 1] = code[1][i], row[3 * tx + 2] = code[2][i];
    }
  }
  if (!job.aovs) return;
  // AOVs: one ray through each pixel centre at shutter close.
  for (int i = 0; i < kTilePixels; ++i) jx[i] = jy[i] = 0.5f, tau[i] = 1.0f;
  CameraRays(job, 1, px, py, jx, jy, tau, &rays);
  for (int p = 0; p < kPackets; ++p) {
    if (!any[p]) continue;
    alignas(64) RTCRayHit16 rh;
    const int base = p * kLanes;
    FillRays(rays.ox + base, rays.oy + base, rays.oz + base, rays.dx + base, rays.dy + base, rays.dz + base,
             rays.tau + base, job.mask, &rh.ray);
    ClearHits(&rh.hit);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect16(valid[p], job.geometry->scene(), &ctx, &rh);
    for (int l = 0; l < kLanes; ++l) {
      const int i = base + l;
      const int x = x0 + LaneX(i), y = y0 + LaneY(i);
      if (x >= job.width || y >= job.height) continue;
      const bool hit = inside[i] && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
      frame.depth.at(x, y) = hit ? rh.ray.tfar[l] : kInf;
      frame.ids.at(x, y) = hit ? static_cast<std::uint32_t>(
                                     job.geometry->shape(job.geometry->ShapeIndex(rh.hit.instID[0][l], rh.hit.geomID[l])).id)
                               : static_cast<std::uint32_t>(ObjectId::kBackground);
    }
  }
}

EYECATCH_SIMD_CLONES
std::uint64_t TraceRecorded(RTCScene scene, unsigned mask, const std::vector<PacketRecord>& packets) {
  std::uint64_t sum = 0;
  for (const PacketRecord& rec : packets) {
    alignas(64) int valid[kLanes];
    for (int l = 0; l < kLanes; ++l) valid[l] = (rec.valid >> l) & 1 ? -1 : 0;
    const RayBatch& b = rec.rays;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    if (rec.shadow) {  // the renderer's flags: incoherent for shadow rays, coherent for primary ones
      alignas(64) RTCRay16 ray;
      FillRays(b.ox, b.oy, b.oz, b.dx, b.dy, b.dz, b.time, mask, &ray);
      rtcOccluded16(valid, scene, &ctx, &ray);
      for (int l = 0; l < kLanes; ++l) sum += ray.tfar[l] < 0.0f ? 1u : 0u;
    } else {
      alignas(64) RTCRayHit16 rh;
      FillRays(b.ox, b.oy, b.oz, b.dx, b.dy, b.dz, b.time, mask, &rh.ray);
      ClearHits(&rh.hit);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(valid, scene, &ctx, &rh);
      for (int l = 0; l < kLanes; ++l) {
        const bool hit = rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;  // a miss leaves primID unset
        sum += hit ? rh.hit.geomID[l] + (std::uint64_t{rh.hit.primID[l]} << 8) : 0u;
      }
    }
  }
  return sum;
}

}  // namespace eyecatch::render::internal
