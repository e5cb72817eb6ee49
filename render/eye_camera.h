#pragma once
// The cameras a scene describes: the eye's model from eye.* (foveated from image size and MAR0 as the
// scene loader resolved them; pinhole and fisheye from image size and horizontal field of view), and
// the third-person video camera from third_person.* (a pinhole at a position, looking at a point,
// with the world's z up). And the eye's frame request: the sampling eye.* asks for.

#include <memory>

#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "core/pinhole_camera.h"
#include "render/eye_renderer.h"
#include "scenes/scene.h"

namespace eyecatch::render {

std::unique_ptr<CameraModel> MakeEyeCamera(const scenes::EyeOptions& eye);

// An eye view of frame `frame_index` sampled as eye.* says (samples, adaptive sampling, smear tier).
FrameRequest EyeFrameRequest(const scenes::EyeOptions& eye, std::uint64_t frame_index);

PinholeCamera ThirdPersonCamera(const scenes::ThirdPersonOptions& third_person);
Eigen::Isometry3d ThirdPersonPose(const scenes::ThirdPersonOptions& third_person);

// The camera-frame pose (x forward, y left, z up) at `from` looking at `to`, level (no roll); looking
// straight up or down, y is the world's y.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace eyecatch::render
