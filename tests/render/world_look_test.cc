// The static world's look: Lambert shading and the sun's shadow, the procedural ground and walls, and
// the world.* keys that colour and scale them.

#include <cmath>

#include <gtest/gtest.h>

#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "tests/render/flat_light.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::render {
namespace {

using testing::FlatLight;
using testing::Linear;
using testing::RenderFixture;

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
      {PoseLookingAt({3.0, 1.0, 1.5}, {3.6, 1.3, 0.0}), tinted.world.ground_color, 1},  // only ground
      {PoseLookingAt({4.0, 0.0, 1.5}, {8.0, 0.0, 1.5}), tinted.world.wall_color, 2},    // only the back wall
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
  const Eigen::Isometry3d X_WC = PoseLookingAt(tp.position, tp.look_at);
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
  const Frame near_plain = plain.Render(camera, PoseLookingAt(from, at), far_ball);
  const Frame far_big = big.Render(camera, PoseLookingAt(2.0 * from, 2.0 * at), far_ball);
  const Frame far_plain = plain.Render(camera, PoseLookingAt(2.0 * from, 2.0 * at), far_ball);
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


}  // namespace
}  // namespace eyecatch::render
