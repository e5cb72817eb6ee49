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
#include "render/internal/srgb.h"
#include "scenes/ball_flight.h"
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

Eigen::Vector3d Linear(const ImageRgb8& im, int x, int y) {
  return {internal::Srgb8ToLinear(im.at(x, y, 0)), internal::Srgb8ToLinear(im.at(x, y, 1)),
          internal::Srgb8ToLinear(im.at(x, y, 2))};
}

// The ball's coverage of each pixel, from the colour image: with the sun off and ambient 1 the ball
// is flat (its albedo), so a pixel is alpha ball + (1 - alpha) background, with the background from
// the same frame rendered without the ball.
struct Coverage {
  double mass = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
};
Coverage BallCoverage(const ImageRgb8& with, const ImageRgb8& without, const Eigen::Vector3d& ball_colour) {
  Coverage c;
  Eigen::Vector2d s1 = Eigen::Vector2d::Zero();
  Eigen::Matrix2d s2 = Eigen::Matrix2d::Zero();
  for (int y = 0; y < with.height(); ++y) {
    for (int x = 0; x < with.width(); ++x) {
      const Eigen::Vector3d b = Linear(without, x, y), d = ball_colour - b;
      const double alpha = std::clamp((Linear(with, x, y) - b).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if (alpha < 0.01) continue;
      const Eigen::Vector2d p(x, y);
      c.mass += alpha;
      s1 += alpha * p;
      s2 += alpha * p * p.transpose();
    }
  }
  c.mean = s1 / c.mass;
  c.cov = s2 / c.mass - c.mean * c.mean.transpose();
  return c;
}

// A scene whose light makes every surface its flat albedo.
scenes::Scene FlatLight() {
  scenes::Scene s = scenes::DefaultScene();
  s.light.sun_intensity = 0.0;
  s.light.ambient = 1.0;
  return s;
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

// Lambert: a lit plane's radiance is albedo (ambient + sun cos). The ground's albedo is textured, so
// compare two lights on the same pixels: the ratio is (a + s cos) / a exactly.
TEST(Renderer, GroundShadingIsLambert) {
  RenderFixture fx;
  fx.scene.light.sun_intensity = 0.0;
  fx.scene.light.ambient = 0.3;
  Renderer ambient_only(fx.scene, fx.body);
  fx.scene.light.sun_intensity = 0.5;
  Renderer with_sun(fx.scene, fx.body);
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(32, 32, DegToRad(10));
  // Open ground over the left hand, out of every shadow (walls and body: the sun is behind, left).
  const Exposure e =
      Exposure::Still(fx.EyeLookingAt(Eigen::Vector3d(3.5, 1.0, 0.0)), {Eigen::Vector3d(50, 50, 50), true, fx.pose.X_WL});
  FrameRequest r;
  const Frame a = ambient_only.Render(camera, e, r), b = with_sun.Render(camera, e, r);
  const double expected = (0.3 + 0.5 * fx.scene.light.sun_direction.normalized().z()) / 0.3;
  double sum = 0;
  int n = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) sum += Linear(b.rgb, x, y).sum() / Linear(a.rgb, x, y).sum(), ++n;
  }
  EXPECT_NEAR(sum / n, expected, 0.01 * expected);
}

TEST(Renderer, TheBackgroundIsTextured) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(128, 96, DegToRad(40));
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(8.0, 0.0, 1.5), Eigen::Vector3d(3.0, 1.0, 0.0)}) {  // wall, ground
    const Frame f = fx.Render(camera, fx.EyeLookingAt(target), Eigen::Vector3d(50, 50, 50));
    double s = 0, s2 = 0;
    for (int y = 0; y < f.rgb.height(); ++y) {
      for (int x = 0; x < f.rgb.width(); ++x) s += f.rgb.at(x, y, 1), s2 += f.rgb.at(x, y, 1) * f.rgb.at(x, y, 1);
    }
    const double n = f.rgb.width() * f.rgb.height(), sd = std::sqrt(s2 / n - (s / n) * (s / n));
    EXPECT_GT(sd, 4.0) << target.transpose();  // 8-bit levels
  }
}

// A camera at `position` looking at `target` (level horizon).
Eigen::Isometry3d CameraAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = position;
  const Eigen::Vector2d d = AzElFromDirection(target - position);
  X.linear() = RotationFromAzEl(d.x(), d.y());
  return X;
}

// Sum of each linear channel over the frame.
Eigen::Vector3d ChannelSums(const ImageRgb8& im) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) sum += Linear(im, x, y);
  }
  return sum;
}

// world.ground_color and world.wall_color multiply the textures' albedo: under flat light a view of
// only ground (or only wall) brightens by exactly that per channel, and a channel multiplied by 1 keeps
// its bytes.
TEST(Renderer, WorldColoursMultiplyTheGroundAndWallAlbedo) {
  scenes::Scene tinted = FlatLight();
  tinted.world.ground_color = Eigen::Vector3d(0.5, 1.0, 1.6);
  tinted.world.wall_color = Eigen::Vector3d(1.4, 0.6, 1.0);
  RenderFixture plain(FlatLight()), coloured(tinted);
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(48, 48, DegToRad(20));
  const Eigen::Vector3d far_ball(50, 50, 50);
  struct Case {
    Eigen::Isometry3d X_WC;
    Eigen::Vector3d factor;
    int unchanged_channel;
  };
  const Case cases[] = {
      {CameraAt({3.0, 1.0, 1.5}, {3.6, 1.3, 0.0}), tinted.world.ground_color, 1},  // only ground
      {CameraAt({4.0, 0.0, 1.5}, {8.0, 0.0, 1.5}), tinted.world.wall_color, 2},    // only the back wall
  };
  for (const Case& v : cases) {
    const Frame a = plain.Render(camera, v.X_WC, far_ball), b = coloured.Render(camera, v.X_WC, far_ball);
    const Eigen::Vector3d ratio = ChannelSums(b.rgb).cwiseQuotient(ChannelSums(a.rgb));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ratio[k], v.factor[k], 0.015 * v.factor[k]) << k;
    int same = 0;
    for (int y = 0; y < 48; ++y) {
      for (int x = 0; x < 48; ++x) same += a.rgb.at(x, y, v.unchanged_channel) == b.rgb.at(x, y, v.unchanged_channel);
    }
    EXPECT_EQ(same, 48 * 48);
    EXPECT_TRUE(a.depth == b.depth);
    EXPECT_TRUE(a.ids == b.ids);
  }
}

// In a view of everything, the world's look changes the ground and wall pixels and no other: the sky,
// the body and the ball keep their bytes (pixels whose 3 x 3 neighbourhood sees the same object).
TEST(Renderer, WorldLookKeysChangeOnlyTheGroundAndWalls) {
  scenes::Scene changed = scenes::DefaultScene();
  changed.world.ground_color = Eigen::Vector3d(1.5, 0.7, 0.4);
  changed.world.wall_color = Eigen::Vector3d(0.6, 0.9, 1.8);
  changed.world.texture_scale = 1.7;
  RenderFixture plain, other(changed);
  const scenes::ThirdPersonOptions& tp = plain.scene.third_person;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(240, 160, DegToRad(tp.fov_deg));
  const Eigen::Isometry3d X_WC = CameraAt(tp.position, tp.look_at);
  const Eigen::Vector3d ball(2.0, -0.2, 1.6);
  const Frame a = plain.Render(camera, X_WC, ball, View::kThirdPerson);
  const Frame b = other.Render(camera, X_WC, ball, View::kThirdPerson);
  ASSERT_TRUE(a.ids == b.ids);
  ASSERT_TRUE(a.depth == b.depth);
  int world = 0, world_changed = 0, kept[3] = {0, 0, 0};  // sky, body, ball
  for (int y = 1; y + 1 < 160; ++y) {
    for (int x = 1; x + 1 < 240; ++x) {
      const std::uint32_t id = a.ids.at(x, y);
      const bool sky = std::isinf(a.depth.at(x, y));
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          interior &= a.ids.at(x + dx, y + dy) == id && std::isinf(a.depth.at(x + dx, y + dy)) == sky;
        }
      }
      if (!interior) continue;
      const bool same = a.rgb.at(x, y, 0) == b.rgb.at(x, y, 0) && a.rgb.at(x, y, 1) == b.rgb.at(x, y, 1) &&
                        a.rgb.at(x, y, 2) == b.rgb.at(x, y, 2);
      if (id == static_cast<std::uint32_t>(ObjectId::kBackground) && !sky) {
        ++world;
        world_changed += !same;
        continue;
      }
      const int which = sky ? 0 : id == static_cast<std::uint32_t>(ObjectId::kBody) ? 1 : 2;
      EXPECT_TRUE(same) << "pixel " << x << "," << y << " (" << (sky ? "sky" : "object " + std::to_string(id)) << ")";
      ++kept[which];
    }
  }
  EXPECT_GT(kept[0], 100);  // the view has sky, body and ball
  EXPECT_GT(kept[1], 100);
  EXPECT_GT(kept[2], 0);
  EXPECT_GT(world, 10000);
  EXPECT_GT(world_changed, 0.95 * world);
}

// world.texture_scale s draws the pattern s times larger: looking at the ground from s times the
// height (from s times the point), the camera sees the image it sees of the unscaled ground.
TEST(Renderer, TextureScaleEnlargesThePattern) {
  scenes::Scene scaled = FlatLight();
  scaled.world.texture_scale = 2.0;
  RenderFixture plain(FlatLight()), big(scaled);
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(64, 64, DegToRad(30));
  // Steeply down, so that from twice the height no wall comes into view.
  const Eigen::Vector3d from(3.0, 1.0, 1.2), at(3.3, 1.1, 0.0), far_ball(50, 50, 50);
  const Frame near_plain = plain.Render(camera, CameraAt(from, at), far_ball);
  const Frame far_big = big.Render(camera, CameraAt(2.0 * from, 2.0 * at), far_ball);
  const Frame far_plain = plain.Render(camera, CameraAt(2.0 * from, 2.0 * at), far_ball);
  auto mean_abs_diff = [](const ImageRgb8& p, const ImageRgb8& q) {
    double d = 0;
    for (int y = 0; y < p.height(); ++y) {
      for (int x = 0; x < p.width(); ++x) {
        for (int c = 0; c < 3; ++c) d += std::abs(int(p.at(x, y, c)) - int(q.at(x, y, c)));
      }
    }
    return d / (3.0 * p.width() * p.height());
  };
  EXPECT_LT(mean_abs_diff(near_plain.rgb, far_big.rgb), 0.2);  // 8-bit levels: rounding only
  EXPECT_GT(mean_abs_diff(near_plain.rgb, far_plain.rgb), 3.0);  // the unscaled pattern looks different
}

// Motion blur, closed forms. With the sun off the ball is flat, and its blurred image is the still one
// convolved with its path: the coverage mass is the same, the centroid moves to the path's time
// average, and along the motion the variance grows by L^2 / 12 for a uniform streak of length L.
class MotionBlur : public ::testing::Test {
 protected:
  MotionBlur() : fx(FlatLight()) {
    X_WE = fx.EyeLookingAt(fx.EyePosition() + DirectionFromAzEl(0.0, DegToRad(20)));
    request.samples_per_pixel = 64;
  }
  Exposure Still(const Eigen::Vector3d& ball) const { return Exposure::Still(X_WE, {ball, true, fx.pose.X_WL}); }
  Coverage Measure(const Exposure& e) {
    Exposure none = e;
    none.open.ball_visible = none.close.ball_visible = false;
    for (auto& s : none.inner) s.ball_visible = false;
    return BallCoverage(fx.renderer.Render(camera, e, request).rgb, fx.renderer.Render(camera, none, request).rgb,
                        fx.scene.ball.color);
  }
  Eigen::Vector2d Project(const Eigen::Isometry3d& X_WC, const Eigen::Vector3d& p) const {
    return *camera.RayToPixel(X_WC.inverse() * p);
  }

  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(160, 96, DegToRad(30));
  Eigen::Isometry3d X_WE;
  FrameRequest request;
};

TEST_F(MotionBlur, AMovingBallLeavesAStreakOfTheExpectedLength) {
  const Eigen::Vector3d start = fx.EyePosition() + 3.0 * DirectionFromAzEl(0.03, DegToRad(20));
  const Eigen::Vector3d end = start - 0.4 * X_WE.linear().col(1);  // 40 cm to the right in one exposure
  const Coverage still = Measure(Still(0.5 * (start + end)));
  Exposure e = Still(end);
  e.open.p_WBall = start;
  const Coverage blur = Measure(e);
  const double expected = (Project(X_WE, end) - Project(X_WE, start)).norm();
  ASSERT_GT(expected, 30.0);
  const double length = std::sqrt(12.0 * (blur.cov(0, 0) - still.cov(0, 0)));
  EXPECT_NEAR(length, expected, 0.1 * expected);
  EXPECT_NEAR(blur.mass, still.mass, 0.05 * still.mass);
  EXPECT_NEAR(blur.cov(1, 1), still.cov(1, 1), 0.1 * still.cov(1, 1));  // no smear across the motion
  EXPECT_LT((blur.mean - 0.5 * (Project(X_WE, start) + Project(X_WE, end))).norm(), 0.5);
}

TEST_F(MotionBlur, ASaccadeSmearsTheStillWorld) {
  // The eye turns 7 degrees to the left during the exposure (a saccade's peak speed over a few ms);
  // the ball does not move.
  const Eigen::Vector3d ball = fx.EyePosition() + 3.0 * DirectionFromAzEl(0.0, DegToRad(20));
  Exposure e = Still(ball);
  e.X_WC_open.linear() = Eigen::AngleAxisd(-DegToRad(7), Eigen::Vector3d::UnitZ()) * X_WE.linear();
  const Coverage still = Measure(Still(ball));
  const Coverage blur = Measure(e);
  const double expected = (Project(e.X_WC_open, ball) - Project(e.X_WC_close, ball)).norm();
  ASSERT_GT(expected, 30.0);
  EXPECT_NEAR(std::sqrt(12.0 * (blur.cov(0, 0) - still.cov(0, 0))), expected, 0.1 * expected);
}

TEST_F(MotionBlur, InnerKeyframesShapeTheStreak) {
  // Fast then slow: 80 % of the way in the first half of the exposure. The time-averaged position is
  // (0.4 + 0.9) / 2 = 0.65 of the way, not 0.5.
  const Eigen::Vector3d start = fx.EyePosition() + 3.0 * DirectionFromAzEl(0.03, DegToRad(20));
  const Eigen::Vector3d step = -0.2 * X_WE.linear().col(1);
  Exposure e = Still(start + step);
  e.open.p_WBall = start;
  e.X_WC_inner = {X_WE};
  e.inner = {e.close};
  e.inner[0].p_WBall = start + 0.8 * step;
  const Coverage blur = Measure(e);
  const Eigen::Vector2d a = Project(X_WE, start), b = Project(X_WE, start + step);
  const double along = (blur.mean - a).dot((b - a).normalized()) / (b - a).norm();
  EXPECT_NEAR(along, 0.65, 0.03);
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
  EXPECT_EQ(fx.renderer.TraceBare(rays), fx.renderer.TraceBare(rays));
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
