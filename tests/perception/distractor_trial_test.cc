// The default trial with a ball-coloured distractor 10 degrees from the ball: the gate, not the
// truth, keeps the right ball in every frame (the truth only scores it, here).

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/camera_model.h"
#include "core/rotation.h"
#include "core/units.h"
#include "core/frame_metadata.h"
#include "scenes/humanoid.h"
#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"

namespace eyecatch {
namespace {

TEST(DistractorTrial, TheGateKeepsTheBallInEveryFrame) {
  scenes::Scene scene = scenes::DefaultScene();
  // Where the eye is before the throw, and the launch point turned 10 degrees to the left about it:
  // the same size and colour, at the same distance.
  const scenes::Humanoid body(scene.character);
  const Eigen::Vector3d eye = body.ForwardKinematics(body.rest()).X_WL[scenes::kHead] * body.X_HE0().translation();
  const Eigen::Vector3d launch = scene.ball.launch.position;
  scenes::Distractor d;
  d.position = eye + Eigen::AngleAxisd(DegToRad(10), Eigen::Vector3d::UnitZ()) * (launch - eye);
  d.radius_m = scene.ball.radius_m;
  d.color = scene.ball.color;
  scene.world.distractors.push_back(d);
  // And 10 degrees to the right, a larger one nearer the eye, which a detector without the gate takes
  // for the ball (the largest blob), so that the gate is what keeps the ball.
  scenes::Distractor big = d;
  big.position = eye + 0.5 * (Eigen::AngleAxisd(DegToRad(-10), Eigen::Vector3d::UnitZ()) * (launch - eye));
  big.radius_m = 0.15;
  scene.world.distractors.push_back(big);
  scene.output.eye_frames = scene.output.video = scene.output.plots = false;
  // The gate in isolation: measurements used as they are made. (With the person's 100 ms delay the
  // first estimate's gate is a prediction 100 ms ahead from an unknown velocity, wide enough to take
  // in a distractor 10 degrees off.)
  scene.perception.latency_s = 0.0;

  sim::ClosedLoop loop(scene);
  std::unique_ptr<CameraModel> camera;
  int frames = 0, measured = 0, distractor_in_view = 0, near_each_other = 0, larger_than_ball = 0;
  bool more = true;
  while (more) {
    more = loop.Step();
    const sim::TrialResult r = loop.Result();
    const sim::TickRecord& rec = r.timeline.back();
    const FrameMetadata md = loop.eye_metadata();
    if (!camera) camera = MakeCamera(md.camera);
    const Eigen::Isometry3d X_EW = md.X_WE.inverse();
    const auto uv_ball = camera->RayToPixel(X_EW * rec.ball_W);
    const auto uv_other = camera->RayToPixel(X_EW * d.position), uv_big = camera->RayToPixel(X_EW * big.position);
    ++frames;
    distractor_in_view += uv_other.has_value();
    if (r.caught && rec.t_s >= r.catch_time_s) continue;  // in the hand: the trial is scored up to the catch
    const double apart_deg = RadToDeg(AngleBetween(rec.ball_W - md.X_WE.translation(), d.position - md.X_WE.translation()));
    near_each_other += apart_deg < 15.0;
    if (!rec.meas) continue;
    ++measured;
    ASSERT_TRUE(uv_ball) << rec.t_s;
    // The blob measured is the ball's: within a few pixels of its projection, and nearer it than the
    // distractor's.
    const double to_ball = (rec.blob_px - *uv_ball).norm();
    EXPECT_LT(to_ball, 3.0) << "t " << rec.t_s;
    for (const auto& uv : {uv_other, uv_big}) {
      if (uv) {
        EXPECT_LT(to_ball, (rec.blob_px - *uv).norm()) << "t " << rec.t_s;
      }
    }
    // Would the largest blob be the ball? The images' areas, from their solid angles over the pixels'
    // there (truth, for scoring only).
    if (uv_big) {
      auto area = [&](const Eigen::Vector3d& p_W, double radius, const Eigen::Vector2d& uv) {
        const double rho = std::asin(radius / (p_W - md.X_WE.translation()).norm());
        return 2 * kPi * (1 - std::cos(rho)) / std::pow(camera->PixelAngularSize(uv), 2);
      };
      larger_than_ball += area(big.position, big.radius_m, *uv_big) > area(rec.ball_W, scene.ball.radius_m, *uv_ball);
    }
  }
  const sim::TrialResult r = loop.Result();
  std::printf("%d frames, %d measured, distractor in view in %d, within 15 degrees of the ball in %d, a larger image "
              "than the ball's in %d; %s\n", frames, measured, distractor_in_view, near_each_other, larger_than_ball,
              r.caught ? "caught" : "missed");
  EXPECT_TRUE(r.caught);
  EXPECT_GT(measured, frames / 2);
  EXPECT_GT(distractor_in_view, frames / 2);  // not a test that cannot fail
  EXPECT_GT(near_each_other, 5);
  EXPECT_GE(larger_than_ball, 10);  // the largest blob would then be the wrong one
}

}  // namespace
}  // namespace eyecatch
