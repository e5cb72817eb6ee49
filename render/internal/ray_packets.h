#pragma once
// Embree's 16-wide packets as the renderer fills them (tile_renderer.cc), shared with the bare-Embree
// baseline that replays a frame's recorded rays (TraceRecorded), so the two set up every ray alike.

#include <limits>
#include <vector>

#include <embree3/rtcore.h>

#include "render/internal/tile_renderer.h"

namespace eyecatch::render::internal {

// Sets up an Embree packet; the renderer and the baseline both go through it.
[[gnu::always_inline]] inline void FillRays(const float* ox, const float* oy, const float* oz, const float* dx,
                                            const float* dy, const float* dz, const float* time, unsigned mask,
                                            RTCRay16* ray) {
  for (int l = 0; l < kLanes; ++l) {
    ray->org_x[l] = ox[l], ray->org_y[l] = oy[l], ray->org_z[l] = oz[l];
    ray->dir_x[l] = dx[l], ray->dir_y[l] = dy[l], ray->dir_z[l] = dz[l];
    ray->tnear[l] = 0.0f;
    ray->tfar[l] = std::numeric_limits<float>::infinity();
    ray->time[l] = time[l];
    ray->mask[l] = mask;
    ray->id[l] = static_cast<unsigned>(l);
    ray->flags[l] = 0;
  }
}
[[gnu::always_inline]] inline void ClearHits(RTCHit16* hit) {
  for (int l = 0; l < kLanes; ++l) hit->geomID[l] = hit->instID[0][l] = RTC_INVALID_GEOMETRY_ID;
}

// Appends one packet (its lanes' rays and which are valid) to *record.
void Record(std::vector<PacketRecord>* record, const float* ox, const float* oy, const float* oz, const float* dx,
            const float* dy, const float* dz, const float* time, const int* valid, bool shadow);

}  // namespace eyecatch::render::internal
