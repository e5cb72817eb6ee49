#include <cmath>

#include <gtest/gtest.h>

#include "core/pinhole_camera.h"
#include "sim/visible_snr.h"

namespace eyecatch::sim {
namespace {

double Decode(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

// A grey field with a disc of brighter grey on the optical axis (and a far patch, the ball's
// shadow, that must not count): the SNR is the closed form of n identical pixels.
struct DiscScene {
  PinholeCamera camera{65, 65, 64.0, 64.0, 32.0, 32.0};
  ImageRgb8 with{65, 65, 3, 100}, without{65, 65, 3, 100};
  int changed = 0;
  DiscScene() {
    for (int y = 0; y < 65; ++y) {
      for (int x = 0; x < 65; ++x) {
        if (std::hypot(x - 32, y - 32) <= 4.0) {
          for (int c = 0; c < 3; ++c) with.at(x, y, c) = 150;
          ++changed;
        }
      }
    }
    for (int y = 2; y < 6; ++y) {
      for (int x = 2; x < 6; ++x) with.at(x, y, 0) = 10;
    }
  }
  // The ball's path: still on the axis, 5 px in radius (the disc and its 2 px margin inside it).
  BallPath Path() const { return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), std::atan(5.0 / 64.0)}; }
};

double ClosedForm(int n, const perception::SensorModel& sensor) {
  const double x = Decode(150 / 255.0), d = x - Decode(100 / 255.0);
  const double q = (Decode(150.5 / 255.0) - Decode(149.5 / 255.0)) / std::sqrt(12.0);
  return std::sqrt(3.0 * n * d * d / (sensor.Variance(x) + q * q));
}

TEST(VisibleSnr, IsTheMatchedFilterOfTheDifferenceUnderTheSensorsNoise) {
  const DiscScene s;
  ASSERT_EQ(s.changed, 49);
  for (const perception::SensorModel sensor : {perception::SensorModel{100.0, 3.0}, perception::SensorModel{20.0, 3.0}}) {
    EXPECT_NEAR(VisibleSnr(s.camera, s.with, s.without, s.Path(), sensor), ClosedForm(s.changed, sensor), 1e-9)
        << sensor.light_level << " e-";
  }
  // Fewer photo-electrons, less visible: as 1 / sqrt of the noise variance.
  EXPECT_GT(VisibleSnr(s.camera, s.with, s.without, s.Path(), {100.0, 3.0}),
            2.0 * VisibleSnr(s.camera, s.with, s.without, s.Path(), {20.0, 3.0}));
}

TEST(VisibleSnr, ACleanSensorStillHoldsOnlyItsCodes) {
  // Without sensor noise the quantisation alone: finite, and far above any noisy sensor's.
  const DiscScene s;
  const double clean = VisibleSnr(s.camera, s.with, s.without, s.Path(), {});
  EXPECT_NEAR(clean, ClosedForm(s.changed, {}), 1e-9);
  EXPECT_GT(clean, 10.0 * VisibleSnr(s.camera, s.with, s.without, s.Path(), {1000.0, 3.0}));
}

TEST(VisibleSnr, CountsOnlyPixelsNearTheBallsPath) {
  DiscScene s;
  // The same disc seen from a path that ends 20 px away: none of its pixels is the ball's.
  BallPath away = s.Path();
  away.open = away.close = Eigen::Vector3d(64.0, -20.0, 0.0).normalized();
  EXPECT_EQ(VisibleSnr(s.camera, s.with, s.without, away, {100.0, 3.0}), 0.0);
  // A streak from there to the disc takes it in again.
  away.close = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(VisibleSnr(s.camera, s.with, s.without, away, {100.0, 3.0}), ClosedForm(s.changed, {100.0, 3.0}), 1e-9);
}

}  // namespace
}  // namespace eyecatch::sim
