#include "estimator/chi_square.h"

#include <cmath>

#include <gtest/gtest.h>

namespace eyecatch::estimator {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Closed forms: k = 1: erf(sqrt(x/2)); k = 2: 1 - exp(-x/2); k = 3: erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2).
TEST(ChiSquare, CdfMatchesTheClosedForms) {
  for (double x : {0.01, 0.5, 1.0, 2.5, 7.0, 11.3, 16.0, 30.0, 60.0}) {
    EXPECT_NEAR(ChiSquareCdf(x, 1), std::erf(std::sqrt(x / 2)), 1e-13) << x;
    EXPECT_NEAR(ChiSquareCdf(x, 2), 1 - std::exp(-x / 2), 1e-13) << x;
    EXPECT_NEAR(ChiSquareCdf(x, 3), std::erf(std::sqrt(x / 2)) - std::sqrt(2 * x / kPi) * std::exp(-x / 2), 1e-13) << x;
  }
  EXPECT_EQ(ChiSquareCdf(0.0, 3), 0.0);
  EXPECT_EQ(ChiSquareCdf(INFINITY, 3), 1.0);
}

TEST(ChiSquare, QuantileInvertsTheCdf) {
  for (double p : {0.005, 0.05, 0.5, 0.95, 0.99, 0.999, 0.9999}) {
    EXPECT_NEAR(ChiSquareQuantile(p, 2), -2 * std::log(1 - p), 1e-9) << p;
    for (int k : {1, 3, 6, 300, 600}) EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, k), k), p, 1e-10) << p << " " << k;
  }
  EXPECT_NEAR(ChiSquareQuantile(0.99, 3), 11.3449, 1e-4);   // tables
  EXPECT_NEAR(ChiSquareQuantile(0.999, 3), 16.2662, 1e-4);
  EXPECT_TRUE(std::isinf(ChiSquareQuantile(1.0, 3)));
}

TEST(ChiSquare, MeanBandIsCentredOnTheDegreesOfFreedom) {
  const ChiSquareBand b = MeanChiSquareBand(6, 100, 0.99);
  EXPECT_LT(b.lo, 6.0);
  EXPECT_GT(b.hi, 6.0);
  EXPECT_TRUE(b.Contains(6.0));
  EXPECT_FALSE(b.Contains(7.0));
}

}  // namespace
}  // namespace eyecatch::estimator
