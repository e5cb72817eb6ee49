// A motion-blurred exposure against closed forms: a moving ball's streak and a turning eye's smear.

#include <cmath>

#include <gtest/gtest.h>

#include "core/pinhole_camera.h"
#include "core/units.h"
#include "tests/render/flat_light.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::render {
namespace {

using testing::BallCoverage;
using testing::Coverage;
using testing::FlatLight;
using testing::RenderFixture;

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


}  // namespace
}  // namespace eyecatch::render
