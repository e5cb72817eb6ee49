#pragma once
// The renderer: an Embree ray tracer that draws what a camera model sees from a pose, over an
// exposure, for the eye (foveated, pinhole or fisheye: any core CameraModel) and for the third-person
// video. Built once per trial from the scene (static geometry committed once) and the humanoid's
// shapes; each frame places the moving instances (ball, body links) over the exposure and traces.
//
// Per pixel and sample (pbrt's "the sampler, the camera and the scene meet in one place"):
//   1. sample:  jitter (x, y) in the pixel and a time tau in [0, 1) of the exposure, stratified, from a
//               stream keyed by (seed, frame, pixel, sample) only (render/internal/pixel_sampler.h);
//   2. camera:  the model's ray through the jittered pixel (CameraModel::PixelsToRaysSoA), carried to
//               the world by the camera pose at tau (slerp between keyframes);
//   3. trace:   16-wide packets (rtcIntersect16) over fixed tiles, so a ray's packet never depends on
//               the thread count; the moving instances are at tau too (Embree motion blur);
//   4. shade:   albedo x (ambient + sun x cos x shadow ray), with the exact normal of the analytic shape
//               the triangles tessellate, shadow rays in packets (rtcOccluded16); misses see the sky;
//   5. pixel:   the mean over samples (linear), optional sensor noise (shot noise at the scene's light
//               level plus read noise, seeded by (seed, frame, pixel)), then sRGB 8 bit.
// With adaptive sampling a first pass over the whole frame traces sample 0 of every pixel; only the
// 4 x 4 packets near an edge of what it saw (another object, a depth jump, a colour difference above
// the threshold, a moving instance; render/internal/adaptive_sampling.h) get samples 1 .. spp - 1,
// the others keep their one sample. A refined pixel therefore has full sampling's value to the bit,
// and a camera moving during the exposure samples every pixel fully. The smear tier
// (smear_samples_per_pixel) gives the packets near the ball's outline at any time of the exposure,
// when it moves (found from its keyframes and the camera path, render/internal/smear_footprint.h),
// more samples with as many time strata: a few time samples print a moving ball as speckle (each
// pixel of a streak sees it in 1 of 4 samples or 2), which breaks a long faint streak into fragments
// no real exposure makes, and the ball is what the eye measures (the moving body, larger and slower,
// keeps samples_per_pixel). A tier pixel is to the bit what full sampling at the tier's count gives.
// A saccade or a fast ball therefore smears the image by itself: blur is sampled, not a filter.
//
// Determinism: each renderer runs one Embree ISA, the best the CPU supports or the one
// EYECATCH_EMBREE_ISA pins (render/internal/embree_isa.h), and every output records it; ISAs differ
// in the last bits, so references are compared with tolerances. Our own batch loops use no libm
// (core/float_math.h) and no FMA contraction, so the same seed and ISA give the same bytes with any
// thread count.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/image.h"
#include "scenes/humanoid.h"
#include "scenes/scene.h"

namespace eyecatch::render {

// What moves, at one instant.
struct SceneState {
  Eigen::Vector3d p_WBall = Eigen::Vector3d::Zero();
  bool ball_visible = true;  // false inside perception.occlusions: the eye does not see the ball
  std::array<Eigen::Isometry3d, scenes::kNumLinks> X_WL;
};

// One exposure: camera pose and scene state at shutter open and close, and optionally between them.
// Equal states: no blur. With n inner keyframes, keyframe i (0-based) is at exposure fraction
// (i + 1) / (n + 1); motion is piecewise between consecutive keyframes (camera rotation by slerp,
// positions and instance transforms linear), so a saccade, whose speed changes within one frame,
// smears as it moved. X_WC_inner and inner have the same length (at most 127).
struct Exposure {
  Eigen::Isometry3d X_WC_open = Eigen::Isometry3d::Identity();  // camera frame: x forward, y left, z up
  Eigen::Isometry3d X_WC_close = Eigen::Isometry3d::Identity();
  SceneState open, close;
  std::vector<Eigen::Isometry3d> X_WC_inner;
  std::vector<SceneState> inner;

  // Camera and scene the same at shutter open and close: a still frame.
  static Exposure Still(const Eigen::Isometry3d& X_WC, const SceneState& state) {
    Exposure e;
    e.X_WC_open = e.X_WC_close = X_WC;
    e.open = e.close = state;
    return e;
  }

  // The camera and the scene at one instant of the exposure.
  struct Keyframe {
    Eigen::Isometry3d X_WC;
    SceneState state;
  };
  // An exposure of `steps` keyframes at equal steps, at(0) at shutter open to at(steps - 1) at close
  // (the loop's, `render`'s and every exposure built from a motion); steps <= 1: a still frame of at(0).
  static Exposure Sampled(int steps, const std::function<Keyframe(int k)>& at) {
    if (steps <= 1) {
      const Keyframe still = at(0);
      return Still(still.X_WC, still.state);
    }
    Exposure e;
    Keyframe close = at(steps - 1), open = at(0);
    e.X_WC_close = close.X_WC, e.close = std::move(close.state);
    e.X_WC_open = open.X_WC, e.open = std::move(open.state);
    for (int k = 1; k + 1 < steps; ++k) {
      Keyframe inner = at(k);
      e.X_WC_inner.push_back(inner.X_WC);
      e.inner.push_back(std::move(inner.state));
    }
    return e;
  }
};

enum class View {
  kEye,          // the character's eye: its own head is not drawn (the eye sits inside it)
  kThirdPerson,  // everything
};

// Instance ids written to the id AOV.
enum class ObjectId : std::uint32_t { kBackground = 0, kBall = 1, kBody = 2, kDistractor = 3 };

// A rectangle of pixels: columns x .. x + width - 1, rows y .. y + height - 1.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

struct FrameRequest {
  View view = View::kEye;
  int samples_per_pixel = 4;
  std::uint64_t frame_index = 0;  // keys the per-pixel random streams
  bool aovs = false;              // also depth and object id (from one ray through each pixel centre)
  bool sensor_noise = true;       // eye views get the scene's sensor noise (eye.light_level > 0)
  bool adaptive_sampling = false; // one sample where the first pass shows no edge (see above)
  float adaptive_threshold = 16.0f;  // sRGB levels between neighbouring first-pass pixels that make an edge
  int smear_samples_per_pixel = 0;  // the smear tier's samples (near the moving ball); none unless above samples_per_pixel
  // Only the 16 x 16 tiles that meet this rectangle are traced (adaptive sampling among them: a pixel
  // not traced is no traced pixel's neighbour); elsewhere the frame is black, depth +inf, id 0, and
  // the ray counts are of the traced tiles. Inside, a pixel has a full frame's value except where
  // adaptive sampling decided otherwise next to the region's border.
  std::optional<PixelRect> region;
};

struct Frame {
  ImageRgb8 rgb;              // sRGB, 3 channels
  ImageF depth;               // metres along the centre ray at shutter close; +inf where nothing is hit (with aovs)
  Image<std::uint32_t> ids;   // ObjectId of the centre ray (with aovs)
  Image<std::uint16_t> samples;  // samples each pixel got: samples_per_pixel, 1 where adaptive sampling kept one, or the smear tier's (with aovs)
  // Rays traced for the colour image (the AOVs' centre rays not counted), and the primary rays full
  // sampling would have traced (valid pixels x samples per pixel, the smear tier's in its packets).
  std::int64_t primary_rays = 0, shadow_rays = 0, full_primary_rays = 0;
};

// The rays one frame traced, packet by packet in tile order (see Renderer::RecordRays).
class RecordedRays {
 public:
  RecordedRays();
  ~RecordedRays();
  RecordedRays(RecordedRays&&) noexcept;
  RecordedRays& operator=(RecordedRays&&) noexcept;
  std::int64_t primary_rays() const;
  std::int64_t shadow_rays() const;

 private:
  friend class Renderer;
  struct Data;
  std::unique_ptr<Data> data_;
};

class Renderer {
 public:
  // Throws InputError when EYECATCH_EMBREE_ISA names an unknown ISA or one this CPU cannot run.
  Renderer(const scenes::Scene& scene, const scenes::Humanoid& body);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Not thread-safe across calls (it sets instance transforms); parallel inside.
  Frame Render(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request);

  // The Embree instruction set the device runs (recorded in image metadata and trial.json).
  const std::string& isa() const;
  // Triangles in the scene (static world, ball and body), for reports.
  int num_triangles() const;

  // For the bench's baseline (bench/render_bench.cc): RecordRays renders like Render and also keeps
  // every primary and shadow packet it traced; TraceBare then traces exactly those packets again with
  // nothing but rtcIntersect16 and rtcOccluded16 over the same tiles and threads (no sampling, no
  // camera, no shading), in the state the last Render or RecordRays left the scene in. It returns a
  // checksum of the hits so that the work cannot be optimised away.
  Frame RecordRays(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request,
                   RecordedRays* rays);
  std::uint64_t TraceBare(const RecordedRays& rays) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace eyecatch::render
