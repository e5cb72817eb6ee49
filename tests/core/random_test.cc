#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"

namespace eyecatch {
namespace {

TEST(RandomStream, DependsOnlyOnWhere) {
  RandomStream a(7, StreamPurpose::kPixelSample, {3, 1000});
  RandomStream b(7, StreamPurpose::kPixelSample, {3, 1000});
  RandomStream c(7, StreamPurpose::kPixelSample, {3, 1001});
  RandomStream d(7, StreamPurpose::kSensorNoise, {3, 1000});
  for (int i = 0; i < 100; ++i) {
    const auto x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    EXPECT_NE(x, c.NextU64());
    EXPECT_NE(x, d.NextU64());
  }
}

TEST(RandomStream, UniformAndNormalMoments) {
  RandomStream r(1, StreamPurpose::kTest, {});
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u, su2 += u * u;
    const double z = r.Normal();
    sn += z, sn2 += z * z;
  }
  // Means within 5 standard errors.
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(su2 / n - std::pow(su / n, 2), 1.0 / 12, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(double(n)));
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

}  // namespace
}  // namespace eyecatch
