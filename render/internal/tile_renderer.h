#pragma once
// The renderer's inner loop: one 16 x 16 pixel tile, traced as sixteen 16-wide packets (4 x 4 pixels
// each) per sample pass. Tiles, not threads, decide which rays share a packet, so the same rays meet
// in the same packets with any thread count. Per pass: the sampler's jitter and times, the camera
// model's rays (a batch of up to four passes), the camera path to the world, rtcIntersect16, shading
// (render/internal/shading.h), rtcOccluded16 towards the sun, and the sums per pixel; then the mean,
// the sensor noise and sRGB. With a record, every traced packet is kept (RecordedRays, for the
// bench's bare-Embree baseline, TraceRecorded).
//
// Adaptive sampling (render/internal/adaptive_sampling.h) splits a tile in two: RenderTileFirstPass
// traces sample 0 of every pixel and keeps its sums and what it saw; after every tile's first pass
// and the neighbour tests, RenderTileRefine traces samples 1 .. spp - 1 of the refined packets only, adds
// them to the kept sums (in sample order, so a refined pixel's sum is full sampling's to the bit) and
// finishes the tile: the mean over the samples each pixel got, the sensor noise, sRGB.
//
// The smear tier (FrameRequest::smear_samples_per_pixel): the packets near the ball's sweep
// (render/internal/smear_footprint.h) are traced with the tier's own sampler (its own time strata,
// samples 0 .. smear spp - 1) instead of the frame's, because a few time samples print a moving ball
// as speckle; with adaptive sampling their pass-1 sample only feeds the neighbour tests.

#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include "core/camera_model.h"
#include "render/eye_renderer.h"
#include "render/internal/adaptive_sampling.h"
#include "render/internal/camera_path.h"
#include "render/internal/pixel_sampler.h"
#include "render/internal/scene_geometry.h"
#include "render/internal/sensor_noise.h"
#include "render/internal/shading.h"

namespace eyecatch::render::internal {

inline constexpr int kTile = 16;
inline constexpr int kLanes = kPacketLanes;

// The per-lane fields of 16 rays: what the renderer computes for each packet and the bench replays.
struct alignas(64) RayBatch {
  float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes], time[kLanes];
};

// A traced packet: its rays, which lanes were active, and whether it was a shadow packet.
struct PacketRecord {
  RayBatch rays;
  std::uint16_t valid = 0;
  bool shadow = false;
};

// Rays a tile traced (AOV rays not counted), and the primary rays full sampling would trace there.
struct RayCount {
  std::int64_t primary = 0, shadow = 0, full_primary = 0;
};

// Adaptive sampling's state between the passes: pass 1's sums by tile (r, g, b of the tile's pixels
// in lane order), what it saw, and the neighbour tests and edge flags made from that.
struct AdaptivePass {
  float threshold_levels = 16.0f;
  std::vector<float> sums;
  FirstLook look;
  std::vector<std::uint8_t> right, down, edge;
};

// What the tiles of one frame share.
struct FrameJob {
  const SceneGeometry* geometry = nullptr;
  const CameraModel* camera = nullptr;
  const CameraPath* path = nullptr;
  const PixelSampler* sampler = nullptr;
  const PixelSampler* smear_sampler = nullptr;  // the smear tier's, or null (no tier)
  const std::uint8_t* smear_blocks = nullptr;    // its 4 x 4 blocks (SmearBlocks), with smear_sampler
  int smear_blocks_x = 0, smear_blocks_y = 0;
  ShadeTables tables;
  const float* sun_x = nullptr;  // kLanes copies each: the shadow rays' direction
  const float* sun_y = nullptr;
  const float* sun_z = nullptr;
  unsigned mask = kMaskAll;
  bool all_valid = true;  // every pixel centre valid for the camera
  bool aovs = false;
  SensorNoise noise;
  std::uint64_t seed = 0, frame_index = 0;
  int width = 0, height = 0, tiles_x = 0;
  Frame* frame = nullptr;
  std::vector<std::vector<PacketRecord>>* record = nullptr;  // by tile, or null
  std::vector<RayCount>* counts = nullptr;                    // by tile
  AdaptivePass* adaptive = nullptr;                           // null: full sampling (RenderTile)
};

// Full sampling: every sample of every pixel.
void RenderTile(const FrameJob& job, int tile);
// Adaptive sampling's two passes (with job.adaptive; the neighbour tests made between them).
void RenderTileFirstPass(const FrameJob& job, int tile);
void RenderTileRefine(const FrameJob& job, int tile);


// Traces one tile's recorded packets with nothing but rtcIntersect16 and rtcOccluded16 (the same
// flags as the renderer); returns a checksum of the hits.
std::uint64_t TraceRecorded(RTCScene scene, unsigned mask, const std::vector<PacketRecord>& packets);

}  // namespace eyecatch::render::internal
