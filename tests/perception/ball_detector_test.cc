#include <cmath>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/pinhole_camera.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "tests/render/render_fixture.h"

namespace eyecatch::perception {
namespace {

using testing::RenderFixture;

DetectorOptions OptionsFor(const scenes::Scene& s) {
  DetectorOptions o;
  o.ball_color = s.ball.color;
  o.ball_radius_m = s.ball.radius_m;
  return o;
}

struct Errors {
  double angle_rad, range_m, sigma_angle, sigma_range;
};

Errors Measure(RenderFixture& fx, const CameraModel& camera, const Eigen::Isometry3d& X_WE, const Eigen::Vector3d& ball) {
  const BallDetector detector(camera, OptionsFor(fx.scene));
  const auto frame = fx.Render(camera, X_WE, ball);
  const Detection d = detector.Detect(frame.rgb.view(), X_WE, 0.0, std::nullopt);
  EXPECT_TRUE(d.measurement.has_value()) << ReasonName(d.reason);
  if (!d.measurement) return {1e9, 1e9, 0, 0};
  const Eigen::Vector3d p_E = X_WE.inverse() * ball;
  const Eigen::Vector3d z_true = EyeSphericalFromPoint<double>(p_E);
  const Eigen::Vector3d got = PointFromEyeSpherical<double>(d.measurement->z);
  return {AngleBetween(got, p_E), d.measurement->z[2] - z_true[2], std::sqrt(d.measurement->R(1, 1)),
          std::sqrt(d.measurement->R(2, 2))};
}

TEST(BallDetector, FovealBallIsMeasuredToSubPixelAndDepthWithinItsSigma) {
  RenderFixture fx;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  for (double dist : {1.0, 2.5, 5.0}) {
    const Eigen::Vector3d eye = fx.EyePosition();
    const Eigen::Vector3d ball = eye + dist * DirectionFromAzEl(0.1, 0.15);
    const Errors e = Measure(fx, camera, fx.EyeLookingAt(ball), ball);
    EXPECT_LT(e.angle_rad, camera.mar0_rad() / 3) << dist;  // a third of a foveal pixel
    EXPECT_LT(std::abs(e.range_m), 3 * e.sigma_range) << dist;
  }
}

TEST(BallDetector, PeripheralBallIsMeasuredWithALargerSigma) {
  RenderFixture fx;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const Eigen::Vector3d eye = fx.EyePosition();
  const Eigen::Vector3d ball = eye + 2.0 * DirectionFromAzEl(0.0, 0.1);
  const Errors foveal = Measure(fx, camera, fx.EyeLookingAt(ball), ball);
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(eye + 2.0 * DirectionFromAzEl(DegToRad(12), 0.1));
  const Errors peripheral = Measure(fx, camera, X_WE, ball);
  EXPECT_GT(peripheral.sigma_angle, 3 * foveal.sigma_angle);
  EXPECT_GT(peripheral.sigma_range, 2 * foveal.sigma_range);
  EXPECT_LT(peripheral.angle_rad, 3 * peripheral.sigma_angle);
}

TEST(BallDetector, NoBallNoMeasurementWithAReason) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(128, 128, DegToRad(60));
  const BallDetector detector(camera, OptionsFor(fx.scene));
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(Eigen::Vector3d(4, 0, 1.5));
  const auto frame = fx.Render(camera, X_WE, Eigen::Vector3d(-30, 0, 1));  // behind the eye
  const Detection d = detector.Detect(frame.rgb.view(), X_WE, 0.0, std::nullopt);
  EXPECT_FALSE(d.measurement.has_value());
  EXPECT_EQ(d.reason, NoMeasurement::kNoBlob);
  EXPECT_STREQ(ReasonName(d.reason), "no_blob");
}

TEST(BallDetector, GateRejectsABlobFarFromThePrediction) {
  RenderFixture fx;
  const PinholeCamera camera = PinholeCamera::FromFieldOfView(128, 128, DegToRad(60));
  const BallDetector detector(camera, OptionsFor(fx.scene));
  const Eigen::Vector3d ball(3, 0.3, 1.6);
  const Eigen::Isometry3d X_WE = fx.EyeLookingAt(Eigen::Vector3d(3, 0, 1.6));
  const auto frame = fx.Render(camera, X_WE, ball);
  BallEstimate wrong;
  wrong.x << 3, -0.4, 1.6, 0, 0, 0;
  wrong.P = Matrix6d::Identity() * 1e-4;
  const auto gate = PredictGate(wrong, X_WE, camera);
  ASSERT_TRUE(gate);
  EXPECT_EQ(detector.Detect(frame.rgb.view(), X_WE, 0.0, gate).reason, NoMeasurement::kOutsideGate);
  BallEstimate right = wrong;
  right.x.head<3>() = ball + Eigen::Vector3d(0.01, 0.0, 0.01);
  EXPECT_TRUE(detector.Detect(frame.rgb.view(), X_WE, 0.0, PredictGate(right, X_WE, camera)).measurement);
}

}  // namespace
}  // namespace eyecatch::perception
