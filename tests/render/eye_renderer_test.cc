#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/units.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::render {
namespace {

using testing::RenderFixture;

// Centroid of the pixels whose id is `id` (centre-ray AOV).
Eigen::Vector2d IdCentroid(const Frame& f, ObjectId id, int* count) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *count = 0;
  for (int y = 0; y < f.ids.height(); ++y) {
    for (int x = 0; x < f.ids.width(); ++x) {
      if (f.ids.at(x, y) == static_cast<std::uint32_t>(id)) sum += Eigen::Vector2d(x, y), ++*count;
    }
  }
  return *count > 0 ? Eigen::Vector2d(sum / *count) : sum;
}

TEST(Renderer, BallAppearsWhereThePinholeProjectsIt) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(320, 240, DegToRad(60));
  const Eigen::Vector3d ball(3.0, 0.3, 1.7);
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(Eigen::Vector3d(3.0, 0.0, 1.6));
  const Frame f = fx.Render(camera, X_WE, ball);
  int n = 0;
  const Eigen::Vector2d c = IdCentroid(f, ObjectId::kBall, &n);
  const auto expected = camera.RayToPixel(X_WE.inverse() * ball);
  ASSERT_TRUE(expected);
  EXPECT_GT(n, 25);
  EXPECT_LT((c - *expected).norm(), 0.5);
  // Depth AOV: the distance to the ball's surface along the centre ray.
  const int u = static_cast<int>(std::lround(expected->x())), v = static_cast<int>(std::lround(expected->y()));
  EXPECT_NEAR(f.depth.at(u, v), (ball - X_WE.translation()).norm() - fx.scene.ball.radius_m, 0.01);
}

TEST(Renderer, FoveatedBallAtTheCentre) {
  RenderFixture fx;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector3d ball(4.0, 0.2, 1.9);
  const Frame f = fx.Render(camera, fx.EyeLookingAt(ball), ball);
  int n = 0;
  const Eigen::Vector2d c = IdCentroid(f, ObjectId::kBall, &n);
  EXPECT_GT(n, 50);
  EXPECT_LT((c - camera.centre()).norm(), 0.5);
}

TEST(Renderer, SameBytesWithOneOrTwoThreads) {
  RenderFixture fx;
  const auto camera = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  Frame one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = fx.Render(camera, fx.EyeLookingAt(ball), ball);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = fx.Render(camera, fx.EyeLookingAt(ball), ball);
  }
  EXPECT_TRUE(one.rgb == two.rgb);
  EXPECT_TRUE(one.depth == two.depth);
}

TEST(Renderer, TheEyeDoesNotSeeInsideItsHead) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(64, 64, DegToRad(30));
  // Looking straight backwards from inside the head, level: only the head is in the way.
  const Eigen::Vector3d eye = fx.EyePosition();
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(eye + Eigen::Vector3d(-1, 0, 0));
  const Frame eye_view = fx.Render(camera, X_WE, Eigen::Vector3d(50, 0, 1));
  EXPECT_EQ(eye_view.ids.at(32, 32), static_cast<std::uint32_t>(ObjectId::kBackground));
  EXPECT_GT(eye_view.depth.at(32, 32), 1.0);
  // The same ray in the third-person view hits the head from inside.
  const Frame third = fx.Render(camera, X_WE, Eigen::Vector3d(50, 0, 1), View::kThirdPerson);
  EXPECT_EQ(third.ids.at(32, 32), static_cast<std::uint32_t>(ObjectId::kBody));
}

TEST(Renderer, AnOccludedBallIsNotDrawnForTheEye) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(96, 96, DegToRad(40));
  const Eigen::Vector3d ball(3.0, 0.0, 1.6);
  int n = 0;
  IdCentroid(fx.Render(camera, fx.EyeLookingAt(ball), ball, View::kEye, false), ObjectId::kBall, &n);
  EXPECT_EQ(n, 0);
  // A third-person camera (out of the head) still sees it.
  Eigen::Isometry3d X_WC = fx.EyeLookingAt(ball);
  X_WC.translation() += Eigen::Vector3d(0.5, 0, 0);
  IdCentroid(fx.Render(camera, X_WC, ball, View::kThirdPerson, false), ObjectId::kBall, &n);
  EXPECT_GT(n, 0);
}

TEST(Renderer, DistractorsAreDrawnWithTheirOwnId) {
  RenderFixture fx;
  fx.scene.world.distractors.push_back({Eigen::Vector3d(3.0, -0.3, 1.6), 0.05, Eigen::Vector3d(1, 0.45, 0.05)});
  render::Renderer renderer(fx.scene, fx.body);
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(96, 96, DegToRad(40));
  Exposure e;
  e.X_WC_open = e.X_WC_close = fx.EyeLookingAt(Eigen::Vector3d(3.0, 0.0, 1.6));
  e.open.p_WBall = Eigen::Vector3d(3.0, 0.3, 1.6);
  e.open.X_WL = fx.pose.X_WL;
  e.close = e.open;
  FrameRequest r;
  r.aovs = true;
  const Frame f = renderer.Render(camera, e, r);
  int balls = 0, distractors = 0;
  const Eigen::Vector2d cb = IdCentroid(f, ObjectId::kBall, &balls);
  const Eigen::Vector2d cd = IdCentroid(f, ObjectId::kDistractor, &distractors);
  EXPECT_GT(balls, 5);
  EXPECT_GT(distractors, balls);  // larger
  EXPECT_LT(cb.x(), cd.x());      // the ball is on the left (+y), the distractor on the right
}

TEST(Renderer, ShadowDarkensTheGround) {
  RenderFixture fx;
  // A big ball hanging above the ground casts a shadow along -sun.
  const Eigen::Vector3d sun = fx.scene.light.sun_direction;
  const Eigen::Vector3d ground(3.0, 0.5, 0.0);
  const Eigen::Vector3d ball = ground + sun * (0.5 / sun.z());
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(64, 64, DegToRad(20));
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(ground);
  const Frame with = fx.Render(camera, X_WE, ball);
  const Frame without = fx.Render(camera, X_WE, Eigen::Vector3d(50, 50, 1));
  const int u = 32, v = 32;
  EXPECT_LT(with.rgb.at(u, v, 1) + 20, without.rgb.at(u, v, 1));
}

}  // namespace
}  // namespace eyecatch::render
