#include "render/internal/ray_packets.h"

#include <algorithm>
#include <cstdint>

#include "core/float_math.h"

namespace eyecatch::render::internal {

void Record(std::vector<PacketRecord>* record, const float* ox, const float* oy, const float* oz, const float* dx,
            const float* dy, const float* dz, const float* time, const int* valid, bool shadow) {
  PacketRecord& r = record->emplace_back();
  std::copy_n(ox, kLanes, r.rays.ox), std::copy_n(oy, kLanes, r.rays.oy), std::copy_n(oz, kLanes, r.rays.oz);
  std::copy_n(dx, kLanes, r.rays.dx), std::copy_n(dy, kLanes, r.rays.dy), std::copy_n(dz, kLanes, r.rays.dz);
  std::copy_n(time, kLanes, r.rays.time);
  for (int l = 0; l < kLanes; ++l) r.valid |= static_cast<std::uint16_t>(valid[l] != 0) << l;
  r.shadow = shadow;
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
