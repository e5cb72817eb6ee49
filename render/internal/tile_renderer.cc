#include "render/internal/tile_renderer.h"

#include <algorithm>
#include <array>
#include <limits>

#include "core/float_math.h"
#include "render/internal/ray_packets.h"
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

// Rays for `samples` passes over n pixels (centres px, py; jitter jx, jy; times tau; pass after pass).
[[gnu::always_inline]] inline void CameraRays(const FrameJob& job, int n, int samples, const float* px,
                                              const float* py, const float* jx, const float* jy, const float* tau,
                                              TileRays* rays) {
  alignas(64) float cx[kBatch], cy[kBatch], cz[kBatch];
  const int total = samples * n;
  std::copy_n(tau, total, rays->tau);
  job.camera->PixelSamplesToRaysSoA(n, samples, px, py, jx, jy, cx, cy, cz);
  job.path->ToWorld(std::span<const float>(rays->tau, static_cast<std::size_t>(total)), cx, cy, cz, rays->ox,
                    rays->oy, rays->oz, rays->dx, rays->dy, rays->dz);
}

// Pass 1's view of a tile's lanes: the shape hit (kSkyShape for none) and its distance.
struct FirstHits {
  std::int32_t shape[kTilePixels];
  float depth[kTilePixels];
};

// Traces and shades the packet at `ray_base` of the batch, whose lanes are the tile's pixels from
// `pixel_base`; adds each lane's radiance to the tile's sums (and with hits, keeps what it hit).
[[gnu::always_inline]] inline void TracePacket(const FrameJob& job, int ray_base, int pixel_base, const TileRays& r,
                                               const int* valid, TileSums* sums, FirstHits* hits, RayCount* count,
                                               std::vector<PacketRecord>* record) {
  const int base = ray_base;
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
  int active = 0;
  for (int l = 0; l < kLanes; ++l) {
    const bool hit = valid[l] != 0 && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    const std::int32_t s = hit ? job.geometry->ShapeIndex(rh.hit.instID[0][l], rh.hit.geomID[l]) : -1;
    shape[l] = s;
    lo = hit ? std::min(lo, s) : lo;
    hi = std::max(hi, s);
    active += valid[l] != 0;
  }
  if (hits) {
    for (int l = 0; l < kLanes; ++l) hits->shape[pixel_base + l] = shape[l], hits->depth[pixel_base + l] = rh.ray.tfar[l];
  }
  ShadeOut out;
  ShadePacket(job.tables, {ox, oy, oz, dx, dy, dz, tau, rh.ray.tfar, shape, lo, hi}, &out);
  int any_shadow = 0, shadow_rays = 0;
  for (int l = 0; l < kLanes; ++l) any_shadow |= out.shadow[l], shadow_rays += out.shadow[l] != 0;
  count->primary += active;
  count->shadow += shadow_rays;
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

// A tile's pixels in lane order: centres, image index (0 outside), sampler keys, validity by packet.
struct TilePixels {
  int x0 = 0, y0 = 0;
  alignas(64) float px[kTilePixels], py[kTilePixels], rotation[kTilePixels];
  alignas(64) std::uint32_t pixel[kTilePixels], key[kTilePixels];
  alignas(64) int valid[kPackets][kLanes];
  bool inside[kTilePixels];
  std::uint16_t any = 0;  // bit p: packet p holds a valid pixel
};

[[gnu::always_inline]] inline void SetUpTile(const FrameJob& job, int tile, TilePixels* t) {
  static_assert(LaneOf(LaneX(21), LaneY(21)) == 21 && LaneOf(LaneX(kTilePixels - 7), LaneY(kTilePixels - 7)) ==
                    kTilePixels - 7, "lane layout");
  t->x0 = (tile % job.tiles_x) * kTile, t->y0 = (tile / job.tiles_x) * kTile;
  const int width = job.width, height = job.height;
  for (int i = 0; i < kTilePixels; ++i) {
    const int x = t->x0 + LaneX(i), y = t->y0 + LaneY(i);
    t->inside[i] = (x < width) & (y < height);
    t->pixel[i] = static_cast<std::uint32_t>(fmath::SelectInt(t->inside[i], y * width + x, 0));
    t->px[i] = static_cast<float>(x);
    t->py[i] = static_cast<float>(y);
  }
  if (!job.all_valid) {
    for (int i = 0; i < kTilePixels; ++i) {
      t->inside[i] = t->inside[i] && job.camera->IsValidPixel({t->px[i], t->py[i]});
      if (!t->inside[i]) t->pixel[i] = 0;
    }
  }
  t->any = 0;
  for (int p = 0; p < kPackets; ++p) {
    bool any = false;
    for (int l = 0; l < kLanes; ++l) {
      t->valid[p][l] = t->inside[p * kLanes + l] ? -1 : 0;
      any = any || t->inside[p * kLanes + l];
    }
    if (any) t->any = static_cast<std::uint16_t>(t->any | (1u << p));
  }
  job.sampler->PixelKeys(t->pixel, t->key, t->rotation);
}

// Samples [s_begin, s_end) of `sampler` (whose keys t holds) of the tile's packets in `packets` (a bit
// each), added to sums; with hits, what sample s_begin hit.
[[gnu::always_inline]] inline void TraceSamples(const FrameJob& job, const PixelSampler& sampler, const TilePixels& t,
                                                std::uint16_t packets, int s_begin, int s_end, TileSums* sums,
                                                FirstHits* hits, RayCount* count, std::vector<PacketRecord>* record) {
  int list[kPackets], m = 0;
  for (int p = 0; p < kPackets; ++p) {
    if ((packets >> p) & 1u) list[m++] = p;
  }
  if (m == 0) return;
  // The listed packets' pixels side by side: rays are made for them only.
  const int n = m * kLanes;
  alignas(64) float px[kTilePixels], py[kTilePixels], rotation[kTilePixels], jx[kBatch], jy[kBatch], tau[kBatch];
  alignas(64) std::uint32_t key[kTilePixels];
  for (int q = 0; q < m; ++q) {
    const int from = list[q] * kLanes, to = q * kLanes;
    std::copy_n(t.px + from, kLanes, px + to), std::copy_n(t.py + from, kLanes, py + to);
    std::copy_n(t.key + from, kLanes, key + to), std::copy_n(t.rotation + from, kLanes, rotation + to);
  }
  const auto un = static_cast<std::size_t>(n);
  TileRays rays;
  for (int s0 = s_begin; s0 < s_end; s0 += kGroup) {
    const int group = std::min(kGroup, s_end - s0);
    for (int g = 0; g < group; ++g) {
      const int o = g * n;
      sampler.Generate(s0 + g, {key, un}, {rotation, un}, {jx + o, un}, {jy + o, un}, {tau + o, un});
    }
    CameraRays(job, n, group, px, py, jx, jy, tau, &rays);
    for (int g = 0; g < group; ++g) {
      for (int q = 0; q < m; ++q) {
        TracePacket(job, (g * m + q) * kLanes, list[q] * kLanes, rays, t.valid[list[q]], sums,
                    s0 + g == s_begin ? hits : nullptr, count, record);
      }
    }
  }
}

// The samples each packet of a tile got.
using PacketSamples = std::array<std::uint16_t, kPackets>;

// The mean over the samples each packet got, the sensor's noise, sRGB codes, then the tile's rows
// into the image; and the AOVs.
[[gnu::always_inline]] inline void FinishTile(const FrameJob& job, const TilePixels& t, const TileSums& sums,
                                              const PacketSamples& samples) {
  alignas(64) float mean[3][kTilePixels];
  for (int i = 0; i < kTilePixels; ++i) {
    const float inv = 1.0f / static_cast<float>(samples[i / kLanes]);
    mean[0][i] = sums.r[i] * inv, mean[1][i] = sums.g[i] * inv, mean[2][i] = sums.b[i] * inv;
  }
  if (job.noise.enabled()) {
    for (int i = 0; i < kTilePixels; ++i) {
      if (!t.inside[i]) continue;
      float c[3] = {mean[0][i], mean[1][i], mean[2][i]};
      ApplySensorNoise(job.noise, job.seed, job.frame_index, t.pixel[i], c);
      mean[0][i] = c[0], mean[1][i] = c[1], mean[2][i] = c[2];
    }
  }
  alignas(64) std::uint8_t code[3][kTilePixels];
  LinearToSrgb8(3 * kTilePixels, mean[0], code[0]);
  for (int i = 0; i < kTilePixels; ++i) {
    if (!t.inside[i]) code[0][i] = code[1][i] = code[2][i] = 0;
  }
  const int x0 = t.x0, y0 = t.y0;
  Frame& frame = *job.frame;
  for (int ty = 0; ty < kTile && y0 + ty < job.height; ++ty) {
    std::uint8_t* row = &frame.rgb.at(x0, y0 + ty, 0);
    for (int tx = 0; tx < kTile && x0 + tx < job.width; ++tx) {
      const int i = LaneOf(tx, ty);
      row[3 * tx + 0] = code[0][i], row[3 * tx + 1] = code[1][i], row[3 * tx + 2] = code[2][i];
    }
  }
  if (!job.aovs) return;
  for (int i = 0; i < kTilePixels; ++i) {
    const int x = x0 + LaneX(i), y = y0 + LaneY(i);
    if (x >= job.width || y >= job.height || !t.inside[i]) continue;
    frame.samples.at(x, y) = samples[i / kLanes];
  }
  // AOVs: one ray through each pixel centre at shutter close.
  alignas(64) float jx[kTilePixels], jy[kTilePixels], tau[kTilePixels];
  for (int i = 0; i < kTilePixels; ++i) jx[i] = jy[i] = 0.5f, tau[i] = 1.0f;
  TileRays rays;
  CameraRays(job, kTilePixels, 1, t.px, t.py, jx, jy, tau, &rays);
  for (int p = 0; p < kPackets; ++p) {
    if (((t.any >> p) & 1u) == 0) continue;
    alignas(64) RTCRayHit16 rh;
    const int base = p * kLanes;
    FillRays(rays.ox + base, rays.oy + base, rays.oz + base, rays.dx + base, rays.dy + base, rays.dz + base,
             rays.tau + base, job.mask, &rh.ray);
    ClearHits(&rh.hit);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect16(t.valid[p], job.geometry->scene(), &ctx, &rh);
    for (int l = 0; l < kLanes; ++l) {
      const int i = base + l;
      const int x = x0 + LaneX(i), y = y0 + LaneY(i);
      if (x >= job.width || y >= job.height) continue;
      const bool hit = t.inside[i] && rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
      frame.depth.at(x, y) = hit ? rh.ray.tfar[l] : kInf;
      frame.ids.at(x, y) = hit ? static_cast<std::uint32_t>(
                                     job.geometry->shape(job.geometry->ShapeIndex(rh.hit.instID[0][l], rh.hit.geomID[l])).id)
                               : static_cast<std::uint32_t>(ObjectId::kBackground);
    }
  }
}

// The valid pixels of the packets in `packets` (a bit each).
int InsidePixels(const TilePixels& t, std::uint16_t packets = 0xffffu) {
  int n = 0;
  for (int i = 0; i < kTilePixels; ++i) n += t.inside[i] && ((packets >> (i / kLanes)) & 1u) != 0;
  return n;
}

// Samples spp of every packet in `packets`, `others` elsewhere.
PacketSamples Samples(std::uint16_t packets, int spp, int others) {
  PacketSamples n;
  for (int p = 0; p < kPackets; ++p) n[p] = static_cast<std::uint16_t>(((packets >> p) & 1u) != 0 ? spp : others);
  return n;
}

// The tile's sums by lane into the frame's store, or back.
void KeepSums(const TileSums& sums, float* kept) {
  std::copy_n(sums.r, kTilePixels, kept), std::copy_n(sums.g, kTilePixels, kept + kTilePixels);
  std::copy_n(sums.b, kTilePixels, kept + 2 * kTilePixels);
}
void KeptSums(const float* kept, TileSums* sums) {
  std::copy_n(kept, kTilePixels, sums->r), std::copy_n(kept + kTilePixels, kTilePixels, sums->g);
  std::copy_n(kept + 2 * kTilePixels, kTilePixels, sums->b);
}

// The tile's packets in the smear tier (a bit each).
std::uint16_t SmearPackets(const FrameJob& job, const TilePixels& t) {
  if (!job.smear_sampler) return 0;
  std::uint16_t smear = 0;
  for (int b = 0; b < kPackets; ++b) {
    const int bx = t.x0 / 4 + b % 4, by = t.y0 / 4 + b / 4;
    if (bx < job.smear_blocks_x && by < job.smear_blocks_y &&
        job.smear_blocks[static_cast<std::size_t>(by) * job.smear_blocks_x + bx] != 0) {
      smear = static_cast<std::uint16_t>(smear | (1u << b));
    }
  }
  return static_cast<std::uint16_t>(smear & t.any);
}

// The smear tier's packets traced afresh with its sampler into sums (whatever they held dropped), their
// sample counts into samples.
void TraceSmear(const FrameJob& job, TilePixels* t, std::uint16_t smear, TileSums* sums, PacketSamples* samples,
                RayCount* count, std::vector<PacketRecord>* record) {
  if (smear == 0) return;
  const PixelSampler& sampler = *job.smear_sampler;
  sampler.PixelKeys(t->pixel, t->key, t->rotation);  // the same pixel keys, its own rotation of its time strata
  for (int i = 0; i < kTilePixels; ++i) {
    if (((smear >> (i / kLanes)) & 1u) != 0) sums->r[i] = sums->g[i] = sums->b[i] = 0.0f;
  }
  TraceSamples(job, sampler, *t, smear, 0, sampler.samples_per_pixel(), sums, nullptr, count, record);
  for (int p = 0; p < kPackets; ++p) {
    if (((smear >> p) & 1u) != 0) (*samples)[p] = static_cast<std::uint16_t>(sampler.samples_per_pixel());
  }
}

// Full sampling's primary rays for the tile: spp a pixel, the tier's in its packets.
std::int64_t FullPrimary(const FrameJob& job, const TilePixels& t, std::uint16_t smear) {
  const int tier = InsidePixels(t, smear);
  const int mspp = job.smear_sampler ? job.smear_sampler->samples_per_pixel() : 0;
  return static_cast<std::int64_t>(InsidePixels(t) - tier) * job.sampler->samples_per_pixel() +
         static_cast<std::int64_t>(tier) * mspp;
}

}  // namespace

EYECATCH_SIMD_CLONES
void RenderTile(const FrameJob& job, int tile) {
  TilePixels t;
  SetUpTile(job, tile, &t);
  const int spp = job.sampler->samples_per_pixel();
  std::vector<PacketRecord>* record = job.record ? &(*job.record)[tile] : nullptr;
  RayCount& count = (*job.counts)[tile];
  const std::uint16_t smear = SmearPackets(job, t);
  count.full_primary += FullPrimary(job, t, smear);
  TileSums sums;
  const auto others = static_cast<std::uint16_t>(t.any & ~smear);
  TraceSamples(job, *job.sampler, t, others, 0, spp, &sums, nullptr, &count, record);
  PacketSamples samples = Samples(0xffffu, spp, spp);
  TraceSmear(job, &t, smear, &sums, &samples, &count, record);
  FinishTile(job, t, sums, samples);
}

EYECATCH_SIMD_CLONES
void RenderTileFirstPass(const FrameJob& job, int tile) {
  TilePixels t;
  SetUpTile(job, tile, &t);
  std::vector<PacketRecord>* record = job.record ? &(*job.record)[tile] : nullptr;
  TileSums sums;
  FirstHits hits;
  TraceSamples(job, *job.sampler, t, t.any, 0, 1, &sums, &hits, &(*job.counts)[tile], record);
  AdaptivePass& a = *job.adaptive;
  float* kept = a.sums.data() + static_cast<std::size_t>(tile) * 3 * kTilePixels;
  KeepSums(sums, kept);
  // What the pass saw, in image layout: the shape, its distance, its moving flag and sRGB codes.
  alignas(64) std::uint8_t code[3 * kTilePixels];
  LinearToSrgb8(3 * kTilePixels, kept, code);
  FirstLook& look = a.look;
  for (int i = 0; i < kTilePixels; ++i) {
    const int x = t.x0 + LaneX(i), y = t.y0 + LaneY(i);
    if (x >= job.width || y >= job.height) continue;
    const std::size_t j = static_cast<std::size_t>(y) * job.width + x;
    const bool seen = t.inside[i];
    const std::int32_t s = seen ? hits.shape[i] : kInvalidPixel;
    look.shape[j] = s;
    look.depth[j] = seen && s >= 0 ? hits.depth[i] : kInf;
    look.moving[j] = s >= 0 && job.tables.moving[s] != 0 ? 1 : 0;
    look.r[j] = code[i], look.g[j] = code[kTilePixels + i], look.b[j] = code[2 * kTilePixels + i];
  }
}

EYECATCH_SIMD_CLONES
void RenderTileRefine(const FrameJob& job, int tile) {
  TilePixels t;
  SetUpTile(job, tile, &t);
  const int spp = job.sampler->samples_per_pixel();
  std::vector<PacketRecord>* record = job.record ? &(*job.record)[tile] : nullptr;
  RayCount& count = (*job.counts)[tile];
  const std::uint16_t smear = SmearPackets(job, t);
  count.full_primary += FullPrimary(job, t, smear);
  const AdaptivePass& a = *job.adaptive;
  const auto refined = static_cast<std::uint16_t>(RefinedPackets(a.edge.data(), job.width, job.height, t.x0, t.y0) &
                                                  t.any & ~smear);
  TileSums sums;
  KeptSums(a.sums.data() + static_cast<std::size_t>(tile) * 3 * kTilePixels, &sums);
  TraceSamples(job, *job.sampler, t, refined, 1, spp, &sums, nullptr, &count, record);
  PacketSamples samples = Samples(refined, spp, 1);
  TraceSmear(job, &t, smear, &sums, &samples, &count, record);
  FinishTile(job, t, sums, samples);
}

}  // namespace eyecatch::render::internal
