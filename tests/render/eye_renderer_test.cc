#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/fisheye_camera.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/units.h"
#include "render/eye_camera.h"
#include "render/image_compare.h"
#include "render/internal/embree_isa.h"
#include "scenes/ball_flight.h"
#include "tests/render/flat_light.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::render {
namespace {

using testing::BallCoverage;
using testing::Coverage;
using testing::FlatLight;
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

// The coverage-weighted centroid of the rendered ball against the projection of its true centre.
// In the foveated image the ball is drawn where the model maps it: at the fovea (centred, or half a
// pixel off), the centroid is the projection. Further out the image of a disc is not centred on its
// centre's projection (the mapping compresses outwards), which perception must model.
TEST(Renderer, BallCentroidIsTheProjectionOfItsCentre) {
  RenderFixture fx(FlatLight());
  const Eigen::Vector3d eye = fx.EyePosition();
  const Eigen::Vector3d colour = fx.scene.ball.color;
  const auto foveated = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  // Against the sky: the eye looks up 25 degrees.
  const Eigen::Vector3d axis = DirectionFromAzEl(0.2, DegToRad(25));
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(eye + axis);
  struct Case {
    double distance_m, off_u_px, off_v_px;
  };
  for (const Case& k : {Case{3.0, 0.0, 0.0}, Case{3.0, 0.2, -0.3}, Case{6.0, 0.5, 0.0}, Case{6.0, -0.35, 0.4}}) {
    const Eigen::Vector2d uv0 = foveated.centre() + Eigen::Vector2d(k.off_u_px, k.off_v_px);
    const Eigen::Vector3d ball = eye + k.distance_m * (X_WE.linear() * foveated.PixelToRay(uv0));
    const Frame with = fx.Render(foveated, X_WE, ball, View::kEye, true, 16);
    const Frame without = fx.Render(foveated, X_WE, ball, View::kEye, false, 16);
    const Coverage c = BallCoverage(with.rgb, without.rgb, colour);
    const auto expected = foveated.RayToPixel(X_WE.inverse() * ball);
    ASSERT_TRUE(expected);
    EXPECT_LT((c.mean - *expected).norm(), 0.25) << k.distance_m << " " << k.off_u_px << " " << c.mean.transpose();
  }
  // The pinhole, across its field.
  const PinholeCamera pinhole = PinholeCamera::FromFieldOfView(320, 240, DegToRad(50));
  for (const Eigen::Vector2d& uv0 : {Eigen::Vector2d(160.2, 120.4), Eigen::Vector2d(60.7, 50.1), Eigen::Vector2d(270.3, 190.8)}) {
    const Eigen::Vector3d ball = eye + 3.0 * (X_WE.linear() * pinhole.PixelToRay(uv0));
    const Frame with = fx.Render(pinhole, X_WE, ball, View::kEye, true, 16);
    const Frame without = fx.Render(pinhole, X_WE, ball, View::kEye, false, 16);
    const Coverage c = BallCoverage(with.rgb, without.rgb, colour);
    EXPECT_LT((c.mean - uv0).norm(), 0.25) << uv0.transpose() << " -> " << c.mean.transpose();
  }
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

// One exposure with the ball moving, the eye turning, sensor noise, AOVs: the same bytes with one
// thread or two, for every camera model.
TEST(Renderer, SameBytesWithOneOrTwoThreads) {
  RenderFixture fx;
  fx.scene.eye.light_level = 200.0;
  fx.scene.eye.read_noise_e = 3.0;
  Renderer renderer(fx.scene, fx.body);
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  Exposure e;
  e.X_WC_open = fx.EyeLookingAt(ball + Eigen::Vector3d(0, 0.3, 0));
  e.X_WC_close = fx.EyeLookingAt(ball);
  e.X_WC_inner = {fx.EyeLookingAt(ball + Eigen::Vector3d(0, 0.1, 0))};
  e.open.p_WBall = ball - Eigen::Vector3d(0.05, 0.1, 0);
  e.close.p_WBall = ball;
  e.open.X_WL = e.close.X_WL = fx.pose.X_WL;
  e.inner = {e.close};
  e.inner[0].p_WBall = ball - Eigen::Vector3d(0.01, 0.02, 0);
  FrameRequest r;
  r.aovs = true;
  r.frame_index = 17;
  const auto foveated = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const auto pinhole = PinholeCamera::FromFieldOfView(100, 60, DegToRad(50));
  const auto fisheye = FisheyeCamera::FromFieldOfView(90, 90, DegToRad(200));
  const auto wide = FoveatedCamera::FromFieldOfView(72, 72, DegToRad(170), DegToRad(2.5));  // corners invalid
  ASSERT_FALSE(wide.AllPixelsValid());
  for (const CameraModel* camera : std::initializer_list<const CameraModel*>{&foveated, &pinhole, &fisheye, &wide}) {
    Frame one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = renderer.Render(*camera, e, r);
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = renderer.Render(*camera, e, r);
    }
    EXPECT_TRUE(one.rgb == two.rgb) << ToString(camera->Describe().model);
    EXPECT_TRUE(one.depth == two.depth);
    EXPECT_TRUE(one.ids == two.ids);
  }
  // Pixels that see no valid direction are black, with no depth and no object.
  const Frame f = renderer.Render(wide, e, r);
  EXPECT_EQ(f.rgb.at(0, 0, 0) + f.rgb.at(0, 0, 1) + f.rgb.at(0, 0, 2), 0);
  EXPECT_EQ(f.ids.at(71, 71), static_cast<std::uint32_t>(ObjectId::kBackground));
  EXPECT_TRUE(std::isinf(f.depth.at(0, 71)));
  EXPECT_GT(f.rgb.at(36, 36, 0) + f.rgb.at(36, 36, 1), 0);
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

TEST(Renderer, TheHandCanHideTheBallFromTheEye) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(96, 96, DegToRad(30));
  const Eigen::Vector3d eye = fx.EyePosition();
  const Eigen::Vector3d hand = fx.pose.X_WL[scenes::kRHand] * Eigen::Vector3d(0, 0, -0.07);  // mid hand
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(hand);
  // The ball straight behind the hand, further away: hidden; beside it: seen.
  const Eigen::Vector3d behind = eye + 1.8 * (hand - eye);
  const Frame hidden = fx.Render(camera, X_WE, behind);
  int balls = 0;
  IdCentroid(hidden, ObjectId::kBall, &balls);
  EXPECT_EQ(balls, 0);
  EXPECT_EQ(hidden.ids.at(48, 48), static_cast<std::uint32_t>(ObjectId::kBody));
  const Frame seen = fx.Render(camera, X_WE, behind + 0.15 * X_WE.linear().col(1));
  IdCentroid(seen, ObjectId::kBall, &balls);
  EXPECT_GT(balls, 10);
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
  Renderer renderer(fx.scene, fx.body);
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(96, 96, DegToRad(40));
  const Exposure e =
      Exposure::Still(fx.EyeLookingAt(Eigen::Vector3d(3.0, 0.0, 1.6)), {Eigen::Vector3d(3.0, 0.3, 1.6), true, fx.pose.X_WL});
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

TEST(Renderer, SensorNoiseIsSeededAndOnlyForTheEye) {
  RenderFixture fx;
  const auto camera = FoveatedCamera::FromFieldOfView(64, 64, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const Frame clean = fx.Render(camera, fx.EyeLookingAt(ball), ball);
  scenes::Scene dim_scene = scenes::DefaultScene();
  dim_scene.eye.light_level = 50.0;
  RenderFixture dim(dim_scene);
  const Frame a = dim.Render(camera, dim.EyeLookingAt(ball), ball);
  const Frame b = dim.Render(camera, dim.EyeLookingAt(ball), ball);
  EXPECT_TRUE(a.rgb == b.rgb);   // seeded by (seed, frame, pixel)
  EXPECT_FALSE(a.rgb == clean.rgb);
  // Third-person frames have no eye sensor.
  const Frame t_clean = fx.Render(camera, fx.EyeLookingAt(ball), ball, View::kThirdPerson);
  const Frame t_dim = dim.Render(camera, dim.EyeLookingAt(ball), ball, View::kThirdPerson);
  EXPECT_TRUE(t_clean.rgb == t_dim.rgb);
}

TEST(Renderer, RecordedRaysAreTheRenderedOnes) {
  RenderFixture fx;
  const auto camera = FoveatedCamera::FromFieldOfView(64, 48, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const Exposure e = Exposure::Still(fx.EyeLookingAt(ball), {ball, true, fx.pose.X_WL});
  FrameRequest r;
  RecordedRays rays;
  const Frame recorded = fx.renderer.RecordRays(camera, e, r, &rays);
  EXPECT_TRUE(recorded.rgb == fx.renderer.Render(camera, e, r).rgb);
  EXPECT_EQ(rays.primary_rays(), 64 * 48 * 4);
  EXPECT_GT(rays.shadow_rays(), 0);
  EXPECT_LT(rays.shadow_rays(), rays.primary_rays());
  // The bare loop meets what the renderer met (its checksum counts hits and occlusions): nothing in a
  // view of the sky alone, and the same again for the same rays.
  const std::uint64_t sum = fx.renderer.TraceBare(rays);
  EXPECT_NE(sum, 0u);
  EXPECT_EQ(fx.renderer.TraceBare(rays), sum);
  RecordedRays sky;
  const auto narrow = PinholeCamera::FromFieldOfView(64, 48, DegToRad(20));
  const Eigen::Isometry3d up = fx.EyeLookingAt(fx.EyePosition() + Eigen::Vector3d(0.01, 0.0, 1.0));
  fx.renderer.RecordRays(narrow, Exposure::Still(up, {ball, true, fx.pose.X_WL}), r, &sky);
  EXPECT_EQ(sky.primary_rays(), rays.primary_rays());
  EXPECT_EQ(sky.shadow_rays(), 0);  // nothing hit, so nothing lit to cast one
  EXPECT_EQ(fx.renderer.TraceBare(sky), 0u);
}

// Without EYECATCH_EMBREE_ISA the renderer runs the best ISA this CPU has; each other ISA it runs (pinned
// by the variable) gives the same frame within the regression's image tolerances (CompareOptions'
// defaults, which `regress` uses), so references made under one ISA pass under any.
TEST(Renderer, RunsTheBestIsaAndEveryOtherMatchesItWithinTheRegressionTolerances) {
  const char* saved = std::getenv("EYECATCH_EMBREE_ISA");
  const std::string restore = saved != nullptr ? saved : "";
  unsetenv("EYECATCH_EMBREE_ISA");
  RenderFixture best;
  EXPECT_EQ(best.renderer.isa(), ToString(internal::BestSupportedIsa()));
  EXPECT_GT(best.renderer.num_triangles(), 5000);
  const auto camera = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector3d ball(3.0, 0.1, 1.8);
  const Frame reference = best.Render(camera, best.EyeLookingAt(ball), ball);
  int others = 0;
  for (const internal::EmbreeIsa id : internal::kIsasBestFirst) {
    const std::string isa = ToString(id);
    if (isa == best.renderer.isa() || !internal::CpuSupportsIsa(id)) continue;
    setenv("EYECATCH_EMBREE_ISA", isa.c_str(), 1);
    RenderFixture fx;
    EXPECT_EQ(fx.renderer.isa(), isa);
    const Frame frame = fx.Render(camera, fx.EyeLookingAt(ball), ball);
    const CompareResult c = CompareImages(frame.rgb, reference.rgb, CompareOptions{});
    EXPECT_TRUE(c.ok) << isa << " against " << best.renderer.isa() << ": " << c.why;
    ++others;
  }
  if (saved != nullptr) {
    setenv("EYECATCH_EMBREE_ISA", restore.c_str(), 1);
  } else {
    unsetenv("EYECATCH_EMBREE_ISA");
  }
  EXPECT_GE(others, 1) << "no second ISA on this CPU (any x86-64 runs sse2)";
}

}  // namespace
}  // namespace eyecatch::render
