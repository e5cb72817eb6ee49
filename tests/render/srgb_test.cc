#include "render/internal/srgb.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace eyecatch::render::internal {
namespace {

int Exact(float x) {
  const double l = std::clamp(static_cast<double>(x), 0.0, 1.0);
  const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
  return static_cast<int>(std::floor(255.0 * s + 0.5));
}

TEST(Srgb, EncodesEveryFloatAsRoundedSrgb) {
  // A dense sweep, and every code's threshold with its neighbouring floats.
  for (int i = 0; i <= 2000000; ++i) {
    const float x = static_cast<float>(i) / 2000000.0f;
    ASSERT_EQ(LinearToSrgb8(x), Exact(x)) << x;
  }
  for (int c = 1; c <= 255; ++c) {
    const float t = Srgb().threshold[c];
    EXPECT_EQ(LinearToSrgb8(t), c);
    EXPECT_EQ(LinearToSrgb8(std::nextafter(t, 0.0f)), c - 1);
  }
  EXPECT_EQ(LinearToSrgb8(-1.0f), 0);
  EXPECT_EQ(LinearToSrgb8(std::nanf("")), 0);
  EXPECT_EQ(LinearToSrgb8(7.0f), 255);
}

TEST(Srgb, TheBatchFormAgrees) {
  std::vector<float> x;
  for (int i = 0; i <= 300000; ++i) x.push_back(static_cast<float>(i) / 300000.0f);
  for (int c = 1; c <= 255; ++c) {
    const float t = Srgb().threshold[c];
    x.insert(x.end(), {t, std::nextafter(t, 0.0f), std::nextafter(t, 1.0f)});
  }
  x.insert(x.end(), {-1.0f, 0.0f, 1.0f, 2.0f, std::nanf(""), 1e-30f, 0.0031308f});
  std::vector<std::uint8_t> codes(x.size());
  LinearToSrgb8(static_cast<int>(x.size()), x.data(), codes.data());
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(codes[i], LinearToSrgb8(x[i])) << x[i];
}

TEST(Srgb, DecodesBack) {
  for (int c = 0; c <= 255; ++c) EXPECT_EQ(LinearToSrgb8(Srgb8ToLinear(static_cast<std::uint8_t>(c))), c);
}

}  // namespace
}  // namespace eyecatch::render::internal
