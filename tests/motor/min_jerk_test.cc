#include <gtest/gtest.h>

#include "motor/min_jerk.h"

namespace eyecatch::motor {
namespace {

TEST(MinJerk, UnitDisplacementPeakAtMidpointZeroAtEnds) {
  const double t0 = 0.3, tf = 0.7, T = tf - t0;
  // Eq. (2) integrates to one (Simpson's rule on 2000 intervals).
  const int n = 2000;
  double integral = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + T * i / n;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    integral += w * MinJerkVelocity(t0, tf, t);
  }
  integral *= T / n / 3.0;
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_NEAR(MinJerkVelocity(t0, tf, 0.5 * (t0 + tf)), 1.875 / T, 1e-12);
  for (double t = t0; t <= tf; t += T / 97) EXPECT_LE(MinJerkVelocity(t0, tf, t), 1.875 / T + 1e-12);
  EXPECT_EQ(MinJerkVelocity(t0, tf, t0), 0.0);
  EXPECT_EQ(MinJerkVelocity(t0, tf, tf), 0.0);
  EXPECT_NEAR(MinJerkAcceleration(t0, tf, t0 + 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(MinJerkAcceleration(t0, tf, tf - 1e-9), 0.0, 1e-6);
  EXPECT_EQ(MinJerkPosition(t0, tf, t0), 0.0);
  EXPECT_EQ(MinJerkPosition(t0, tf, tf), 1.0);
  // Position is the integral of velocity (central difference).
  const double t = 0.42, h = 1e-6;
  EXPECT_NEAR((MinJerkPosition(t0, tf, t + h) - MinJerkPosition(t0, tf, t - h)) / (2 * h), MinJerkVelocity(t0, tf, t), 1e-6);
}

}  // namespace
}  // namespace eyecatch::motor
