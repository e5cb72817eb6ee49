// A ball predicted large is measured on the image binned to its scale (DetectorOptions::
// binned_radius_px): as honest as on the full image and nearly as accurate; a ball the bins show hidden
// or misshapen (beside the hand) is measured on the full image instead, and told.
// Near balls (0.3-1.2 m, where the catch is decided) on the foveated retina and a pinhole eye, gated by
// a prediction a few centimetres off, each frame measured with binning and without.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/foveated_camera.h"
#include "core/median.h"
#include "core/pinhole_camera.h"
#include "core/random.h"
#include "core/rotation.h"
#include "core/units.h"
#include "perception/ball_detector.h"
#include "tests/perception/rendered_set.h"

namespace eyecatch::perception {
namespace {

using testing::TestWorld;

DetectorOptions OptionsFor(const scenes::Scene& s, bool binned) {
  DetectorOptions o;
  o.ball_color = s.ball.color;
  o.ball_radius_m = s.ball.radius_m;
  if (!binned) o.binned_radius_px = 0.0;
  return o;
}

std::optional<Gate> GateNear(const Eigen::Vector3d& p_W, const Eigen::Vector3d& offset, const Eigen::Isometry3d& X_WE,
                             const CameraModel& camera, double radius_m) {
  BallEstimate e;
  e.x << p_W + offset, Eigen::Vector3d::Zero();
  e.P = Matrix6d::Identity() * 0.02 * 0.02;
  return PredictGate(e, X_WE, camera, radius_m);
}

struct Errors {
  int measured = 0, direction_in = 0, range_in = 0, binned = 0;
  std::vector<double> angle, range_rel;
  void Add(const Detection& d, const Eigen::Vector3d& p_E) {
    if (!d.measurement) return;
    const BallMeasurement& m = *d.measurement;
    Eigen::Vector3d e = m.z - EyeSphericalFromPoint<double>(p_E);
    e[0] = WrapAngle(e[0]);
    ++measured;
    binned += d.binning > 1;
    direction_in += e.head<2>().dot(m.R.topLeftCorner<2, 2>().inverse() * e.head<2>()) <= 9.0;
    range_in += std::abs(e[2]) <= 3.0 * std::sqrt(m.R(2, 2));
    angle.push_back(AngleBetween(PointFromEyeSpherical<double>(m.z), p_E));
    range_rel.push_back(std::abs(e[2]) / p_E.norm());
  }
};

TEST(BinnedDetection, ANearBallIsMeasuredAtItsScaleAsHonestlyAsOnPixels) {
  TestWorld world;
  const double R = world.scene.ball.radius_m;
  const auto fov = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const auto pin = PinholeCamera::FromFieldOfView(256, 256, DegToRad(60));
  const BallDetector fov_binned(fov, OptionsFor(world.scene, true)), fov_full(fov, OptionsFor(world.scene, false));
  const BallDetector pin_binned(pin, OptionsFor(world.scene, true)), pin_full(pin, OptionsFor(world.scene, false));
  Errors binned, full;
  int frames = 0;
  for (std::uint64_t i = 0; frames < 40; ++i) {
    RandomStream rng(77, StreamPurpose::kTest, {i});
    const bool pinhole = i % 4 == 3;
    const CameraModel& camera = pinhole ? static_cast<const CameraModel&>(pin) : fov;
    // The ball ahead of the eye at 0.3-1.2 m, up to 25 degrees from the gaze (15 on the pinhole).
    const double range = rng.Uniform(0.3, 1.2), ecc = DegToRad(rng.Uniform(0.0, pinhole ? 15.0 : 25.0));
    const double psi = rng.Uniform(0.0, 2.0 * kPi);
    const Eigen::Vector3d ball = world.EyePosition() + range * DirectionFromAzEl(rng.Uniform(-0.6, 0.2), rng.Uniform(-0.2, 0.3));
    Eigen::Isometry3d X_WE = world.EyeLookingAt(ball);
    X_WE.linear() = X_WE.linear() * Eigen::AngleAxisd(ecc, Eigen::Vector3d(0, std::cos(psi), std::sin(psi)));
    const Eigen::Vector3d p_E = X_WE.inverse() * ball;
    const auto frame = world.Render(camera, X_WE, ball, i);
    if (testing::VisibleFraction(camera, frame, p_E, R) < 1.0) continue;  // wholly visible balls only
    const Eigen::Vector3d offset(rng.Uniform(-0.03, 0.03), rng.Uniform(-0.03, 0.03), rng.Uniform(-0.03, 0.03));
    const auto gate = GateNear(ball, offset, X_WE, camera, R);
    if (!gate || !(gate->radius_px >= 16.0)) continue;  // the claim is about balls the gate would bin
    ++frames;
    const FrameInfo info(X_WE, 0.0, i);
    binned.Add((pinhole ? pin_binned : fov_binned).Detect(frame.rgb.view(), info, gate), p_E);
    full.Add((pinhole ? pin_full : fov_full).Detect(frame.rgb.view(), info, gate), p_E);
  }
  ASSERT_GT(binned.measured, 0);
  std::printf("binned: %d of %d measured (%d on bins), inside 3 sigma %d and %d, median error %.2f arcmin, %.2f%%\n",
              binned.measured, frames, binned.binned, binned.direction_in, binned.range_in,
              Median(binned.angle) / kArcminToRad, 100 * Median(binned.range_rel));
  std::printf("full:   %d of %d measured, inside 3 sigma %d and %d, median error %.2f arcmin, %.2f%%\n", full.measured,
              frames, full.direction_in, full.range_in, Median(full.angle) / kArcminToRad,
              100 * Median(full.range_rel));
  // Every wholly visible near ball is measured, on bins (the full image only where bins fail).
  EXPECT_EQ(binned.measured, frames);
  EXPECT_GE(binned.binned, frames - 2);
  // Honest: inside 3 sigma as on the full image.
  EXPECT_GE(binned.direction_in, std::ceil(0.97 * binned.measured));
  EXPECT_GE(binned.range_in, std::ceil(0.97 * binned.measured));
  // Nearly as accurate: at its scale the ball still spans 8 or more bins in radius, and its outline's
  // bins are means of its pixels, so the cap fit keeps a fraction of a bin.
  EXPECT_LT(Median(binned.angle), 2.0 * Median(full.angle) + 1.0 * kArcminToRad);
  EXPECT_LT(Median(binned.range_rel), 2.0 * Median(full.range_rel) + 0.005);
}

TEST(BinnedDetection, ANearBallPartlyBehindTheHandIsToldAndAWholeOneMeasuredOnBins) {
  // The ball just behind the right hand as the eye sees it near the catch, shifted sideways from all
  // to a fraction of it shown, gated (a prediction 2 cm off): told occluded and measured honestly, or
  // refused when half hidden. On bins an occluded verdict is not trusted (their arcs are too coarse:
  // a third hidden ball was 4 sigma off on 4 x 4 bins), so a hidden ball is measured on pixels, and
  // a whole one beside the hand still on bins.
  TestWorld world;
  const double R = world.scene.ball.radius_m;
  const auto camera = FoveatedCamera::FromFieldOfView(256, 256, DegToRad(90), DegToRad(2.5));
  const BallDetector detector(camera, OptionsFor(world.scene, true));
  const Eigen::Vector3d eye = world.EyePosition();
  const Eigen::Vector3d palm = world.body.PalmPosition_W(world.pose, scenes::Side::kRight);
  const Eigen::Vector3d ray = (palm - eye).normalized();
  const Eigen::Vector3d side = ray.cross(Eigen::Vector3d::UnitZ()).normalized();
  int hidden = 0, told = 0, whole = 0, whole_on_bins = 0;
  const std::vector<double> behinds = {0.15, 0.3};
  for (double behind : behinds) {
    for (double off : {0.02, 0.035, 0.045, 0.05, 0.055, 0.065, 0.09}) {
      const Eigen::Vector3d ball = palm + behind * ray + off * (1 + behind / (palm - eye).norm()) * side;
      const Eigen::Isometry3d X_WE = world.EyeLookingAt(ball);
      const auto frame = world.Render(camera, X_WE, ball);
      const Eigen::Vector3d p_E = X_WE.inverse() * ball;
      const double seen = testing::VisibleFraction(camera, frame, p_E, R);
      const auto gate = GateNear(ball, Eigen::Vector3d(0.02, -0.01, 0.01), X_WE, camera, R);
      ASSERT_TRUE(gate);
      const Detection d = detector.Detect(frame.rgb.view(), {X_WE, 0.0, 0}, gate);
      if (seen > 0.97) {
        ++whole;
        whole_on_bins += d.binning > 1;
        ASSERT_TRUE(d.measurement) << behind << " " << off;
        EXPECT_EQ(d.reason, Reason::kNone) << behind << " " << off;
      } else if (seen <= 0.9 && seen >= 0.3) {
        ++hidden;
        told += d.reason == Reason::kOccluded;
        EXPECT_EQ(d.reason, Reason::kOccluded) << behind << " " << off << " seen " << seen;
      }
      if (!d.measurement) {
        EXPECT_LT(seen, 0.6) << behind << " " << off;
        continue;
      }
      Eigen::Vector3d e = d.measurement->z - EyeSphericalFromPoint<double>(p_E);
      e[0] = WrapAngle(e[0]);
      EXPECT_LE(e.head<2>().dot(d.measurement->R.topLeftCorner<2, 2>().inverse() * e.head<2>()), 9.0)
          << behind << " " << off << " seen " << seen;
      EXPECT_LE(std::abs(e[2]), 3.0 * std::sqrt(d.measurement->R(2, 2))) << behind << " " << off << " seen " << seen;
    }
  }
  const int n = static_cast<int>(behinds.size());
  EXPECT_GE(hidden, 2 * n);
  EXPECT_EQ(told, hidden);
  EXPECT_GE(whole, n);
  EXPECT_EQ(whole_on_bins, whole);
}

}  // namespace
}  // namespace eyecatch::perception
