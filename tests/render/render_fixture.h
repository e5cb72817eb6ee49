#pragma once
// A renderer over the default world with the character standing at rest, for render and perception
// tests: place the ball and the eye, render, look at the pixels.

#include <utility>

#include "core/rotation.h"
#include "render/eye_renderer.h"
#include "scenes/humanoid.h"
#include "scenes/scene_loader.h"

namespace eyecatch::testing {

struct RenderFixture {
  explicit RenderFixture(scenes::Scene s = scenes::DefaultScene()) : scene(std::move(s)) {}

  scenes::Scene scene;
  scenes::Humanoid body{scene.character};
  render::Renderer renderer{scene, body};
  scenes::HumanoidPose pose = body.ForwardKinematics(body.rest());

  Eigen::Vector3d EyePosition() const { return pose.X_WL[scenes::kHead] * body.X_HE0().translation(); }

  // The eye at its place in the head, looking at `target`.
  Eigen::Isometry3d EyeLookingAt(const Eigen::Vector3d& target) const {
    return PoseLookingAt(EyePosition(), target);
  }

  render::Frame Render(const CameraModel& camera, const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& p_ball,
                       render::View view = render::View::kEye, bool ball_visible = true, int spp = 4) {
    const render::Exposure e = render::Exposure::Still(X_WE, {p_ball, ball_visible, pose.X_WL});
    render::FrameRequest r;
    r.view = view;
    r.samples_per_pixel = spp;
    r.aovs = true;
    return renderer.Render(camera, e, r);
  }
};

}  // namespace eyecatch::testing
