// What the observer knows in advance is the nominal ball and the range trials draw it from
// (DetectorOptions): a drawn colour inside the range is still found, and the radius's range adds its
// share to the depth variance exactly.

#include <cmath>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

TEST(ObserverPrior, TheRadiusRangeAddsItsRelativeSpreadToTheDepthVariance) {
  testing::TestWorld world;
  const auto camera = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const Eigen::Isometry3d X_WE = world.Eye(0.1, 0.05);
  const Eigen::Vector3d p_W = X_WE * Eigen::Vector3d(2.5, 0.05, 0.02);
  const render::Frame f = world.Render(camera, X_WE, p_W);
  DetectorOptions exact;
  DetectorOptions ranged = exact;
  ranged.radius_min_m = 0.03, ranged.radius_max_m = 0.045;
  const Detection a = BallDetector(camera, exact).Detect(f.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
  const Detection b = BallDetector(camera, ranged).Detect(f.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
  ASSERT_TRUE(a.measurement && b.measurement);
  EXPECT_EQ(a.measurement->z, b.measurement->z);
  // Uniform on [lo, hi] about the nominal R0: E[(R - R0)^2] = (hi - lo)^2 / 12 + ((lo + hi) / 2 - R0)^2.
  const double rel2 = (std::pow(0.015, 2) / 12 + std::pow(0.0375 - 0.035, 2)) / std::pow(0.035, 2);
  const double range = a.measurement->z[2];
  EXPECT_NEAR(b.measurement->R(2, 2) - a.measurement->R(2, 2), rel2 * range * range, 1e-12);
  EXPECT_TRUE((b.measurement->R.topLeftCorner<2, 2>() == a.measurement->R.topLeftCorner<2, 2>()));
}

TEST(ObserverPrior, ADrawnColourInsideTheJitterRangeIsStillTheBall) {
  scenes::Scene scene = scenes::DefaultScene();
  scene.ball.color = Eigen::Vector3d(1.0, 0.6, 0.05);  // the nominal (1, 0.45, 0.05) with green + 0.15
  testing::TestWorld world(scene);
  const auto camera = FoveatedCamera::FromFieldOfView(128, 128, DegToRad(90), DegToRad(2.5));
  const Eigen::Isometry3d X_WE = world.Eye(0.0, 0.1);
  const Eigen::Vector3d p_E(2.0, 0.0, 0.0);
  const render::Frame f = world.Render(camera, X_WE, X_WE * p_E);
  DetectorOptions nominal;  // the default ball colour
  const Detection miss = BallDetector(camera, nominal).Detect(f.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
  EXPECT_FALSE(miss.measurement) << "outside the nominal colour's tolerance";
  DetectorOptions jittered = nominal;
  jittered.color_jitter = 0.15;
  const Detection hit = BallDetector(camera, jittered).Detect(f.rgb.view(), {X_WE, 0.0, 0}, std::nullopt);
  ASSERT_TRUE(hit.measurement) << ReasonName(hit.reason);
  EXPECT_LT(AngleBetween(PointFromEyeSpherical<double>(hit.measurement->z), p_E), DegToRad(0.1));
}

}  // namespace
}  // namespace eyecatch::perception
