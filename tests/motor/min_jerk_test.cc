#include <gtest/gtest.h>

#include <ceres/jet.h>

#include "motor/min_jerk.h"
#include "motor/submovement.h"

namespace eyecatch::motor {
namespace {

// Simpson's rule on n intervals.
template <typename F>
double Integrate(F f, double a, double b, int n = 2000) {
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * f(a + (b - a) * i / n);
  }
  return sum * (b - a) / n / 3.0;
}

TEST(MinJerk, UnitDisplacementPeakAtMidpointZeroAtEnds) {
  const double t0 = 0.3, tf = 0.7, T = tf - t0;
  // Eq. (2) integrates to one.
  EXPECT_NEAR(Integrate([&](double t) { return MinJerkVelocity(t0, tf, t); }, t0, tf), 1.0, 1e-12);
  EXPECT_NEAR(MinJerkVelocity(t0, tf, 0.5 * (t0 + tf)), 1.875 / T, 1e-12);
  for (double t = t0; t <= tf; t += T / 97) EXPECT_LE(MinJerkVelocity(t0, tf, t), 1.875 / T + 1e-12);
  EXPECT_EQ(MinJerkVelocity(t0, tf, t0), 0.0);
  EXPECT_EQ(MinJerkVelocity(t0, tf, tf), 0.0);
  EXPECT_NEAR(MinJerkAcceleration(t0, tf, t0 + 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(MinJerkAcceleration(t0, tf, tf - 1e-9), 0.0, 1e-6);
  EXPECT_EQ(MinJerkPosition(t0, tf, t0), 0.0);
  EXPECT_EQ(MinJerkPosition(t0, tf, tf), 1.0);
  // Position is the integral of velocity, velocity that of acceleration (central differences).
  const double t = 0.42, h = 1e-6;
  EXPECT_NEAR((MinJerkPosition(t0, tf, t + h) - MinJerkPosition(t0, tf, t - h)) / (2 * h), MinJerkVelocity(t0, tf, t), 1e-6);
  EXPECT_NEAR((MinJerkVelocity(t0, tf, t + h) - MinJerkVelocity(t0, tf, t - h)) / (2 * h),
              MinJerkAcceleration(t0, tf, t), 1e-5);
}

TEST(MinJerk, TemplatedBellMatchesAndDifferentiates) {
  // The fit's Eq. (2) in (onset, duration) is the same function, and its Jet derivatives are exact.
  using Jet = ceres::Jet<double, 2>;
  const double t0 = 0.2, T = 0.5;
  for (double t : {0.1, 0.25, 0.45, 0.69, 0.8}) {
    EXPECT_NEAR(MinJerkVelocityT(t0, T, t), MinJerkVelocity(t0, t0 + T, t), 1e-15);
    const Jet v = MinJerkVelocityT(Jet(t0, 0), Jet(T, 1), t);
    const double h = 1e-7;
    EXPECT_NEAR(v.v[0], (MinJerkVelocityT(t0 + h, T, t) - MinJerkVelocityT(t0 - h, T, t)) / (2 * h), 1e-5);
    EXPECT_NEAR(v.v[1], (MinJerkVelocityT(t0, T + h, t) - MinJerkVelocityT(t0, T - h, t)) / (2 * h), 1e-5);
  }
}

TEST(Profile, LatePeakIsSlowFirstFastSecondHalf) {
  // The report's hand rotation: "small at first half and faster at second half".
  const double t0 = 1.0, tf = 1.4, T = tf - t0;
  EXPECT_NEAR(Integrate([&](double t) { return ProfileVelocity(Profile::kLatePeak, t0, tf, t); }, t0, tf), 1.0, 1e-12);
  EXPECT_NEAR(ProfilePosition(Profile::kLatePeak, t0, tf, t0 + T / 2), 3.0 / 16.0, 1e-15);  // 19% at half time
  EXPECT_NEAR(ProfileVelocity(Profile::kLatePeak, t0, tf, t0 + 0.75 * T), 20 * 27.0 / 256.0 / T, 1e-12);  // peak
  EXPECT_EQ(ProfileVelocity(Profile::kLatePeak, t0, tf, t0), 0.0);
  EXPECT_EQ(ProfileVelocity(Profile::kLatePeak, t0, tf, tf), 0.0);
  EXPECT_EQ(ProfilePosition(Profile::kLatePeak, t0, tf, tf), 1.0);
  const double t = 1.23, h = 1e-6;
  EXPECT_NEAR((ProfilePosition(Profile::kLatePeak, t0, tf, t + h) - ProfilePosition(Profile::kLatePeak, t0, tf, t - h)) / (2 * h),
              ProfileVelocity(Profile::kLatePeak, t0, tf, t), 1e-6);
  // The minimum-jerk profile is Eq. (2).
  EXPECT_EQ(ProfileVelocity(Profile::kMinJerk, t0, tf, t), MinJerkVelocity(t0, tf, t));
}

}  // namespace
}  // namespace eyecatch::motor
