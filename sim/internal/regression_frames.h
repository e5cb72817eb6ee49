#pragma once
// Regression's fixed set of eye frames (sim/regression.h): foveated and pinhole, still and
// motion-blurred, several eccentricities, the ball partly hidden by the hand. Each is a camera, the
// eye's pose at shutter open and close, the ball's and the body's.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/camera_model.h"
#include "perception/ball_detector.h"
#include "render/eye_renderer.h"
#include "scenes/humanoid.h"
#include "scenes/scene.h"

namespace eyecatch::sim::internal {

struct ReferenceFrame {
  std::string name;
  std::string description;
  std::unique_ptr<CameraModel> camera;
  render::Exposure exposure;
  double exposure_s = 0.0;  // the shutter time those poses span (0: a still frame)
};

// The set, seen from the rest posture's eye of `body` in `scene`.
std::vector<ReferenceFrame> ReferenceFrames(const scenes::Scene& scene, const scenes::Humanoid& body);

// What the detector is told about a reference frame (taken at t = 0): the eye's poses over its exposure.
perception::FrameInfo Info(const ReferenceFrame& f, std::uint64_t index);

// A detection as the references store it: {"reason", "area_px", "centre_px", optional "z"}.
nlohmann::ordered_json DetectionJson(const perception::Detection& d);

}  // namespace eyecatch::sim::internal
