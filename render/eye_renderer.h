#pragma once
// The renderer: an Embree ray tracer that draws what a camera model sees from a pose, over an exposure.
// It is built once per trial from the scene (static geometry committed once) and the humanoid's
// shapes; each frame sets the moving instances (ball, body links) at shutter open and close and
// traces. Pixels are independent and their random numbers depend only on (seed, frame, pixel,
// sample), so any thread count gives the same bytes.
//
// Per sample: a jittered position in the pixel and a time in the exposure; the camera pose and every
// moving part are linear between open and close at that time (Embree motion blur for the instances,
// the same interpolation for the camera), so a saccade or a fast ball smears the image by itself.
// Shading: Lambert albedo x (ambient + sun x cos x shadow ray), then sRGB encoding.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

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

// One exposure: camera pose and scene state at shutter open and close. Equal states: no blur.
struct Exposure {
  Eigen::Isometry3d X_WC_open = Eigen::Isometry3d::Identity();  // camera frame: x forward, y left, z up
  Eigen::Isometry3d X_WC_close = Eigen::Isometry3d::Identity();
  SceneState open, close;
};

enum class View {
  kEye,          // the character's eye: its own head is not drawn (the eye sits inside it)
  kThirdPerson,  // everything
};

// Instance ids written to the id AOV.
enum class ObjectId : std::uint32_t { kBackground = 0, kBall = 1, kBody = 2, kDistractor = 3 };

struct FrameRequest {
  View view = View::kEye;
  int samples_per_pixel = 4;
  std::uint64_t frame_index = 0;  // keys the per-pixel random streams
  bool aovs = false;              // also depth and object id (from one ray through each pixel centre)
};

struct Frame {
  ImageRgb8 rgb;              // sRGB, 3 channels
  ImageF depth;               // metres along the centre ray; +inf where nothing is hit (with aovs)
  Image<std::uint32_t> ids;   // ObjectId of the centre ray (with aovs)
};

class Renderer {
 public:
  Renderer(const scenes::Scene& scene, const scenes::Humanoid& body);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Not thread-safe across calls (it sets instance transforms); parallel inside.
  Frame Render(const CameraModel& camera, const Exposure& exposure, const FrameRequest& request);

  // The Embree instruction set the device is pinned to (recorded in image metadata).
  const std::string& isa() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace eyecatch::render
