#include "render/internal/sensor_noise.h"

#include <cmath>

#include <gtest/gtest.h>

namespace eyecatch::render::internal {
namespace {

TEST(SamplePoisson, MomentsAndTheProbabilityOfZero) {
  for (double mean : {0.7, 3.0, 9.5, 12.0, 150.0, 4000.0}) {
    RandomStream rng(5, StreamPurpose::kTest, {static_cast<std::uint64_t>(mean * 10)});
    const int n = 100000;
    double s = 0, s2 = 0;
    int zeros = 0;
    for (int i = 0; i < n; ++i) {
      const double k = static_cast<double>(SamplePoisson(mean, rng));
      s += k, s2 += k * k, zeros += k == 0;
    }
    const double m = s / n, var = s2 / n - m * m;
    EXPECT_NEAR(m, mean, 4 * std::sqrt(mean / n)) << mean;                     // 4 sigma
    EXPECT_NEAR(var, mean, 4 * mean * std::sqrt(2.0 / n) + 0.02 * mean) << mean;  // var of var ~ 2 mean^2 / n
    const double p0 = std::exp(-mean);
    EXPECT_NEAR(zeros / static_cast<double>(n), p0, 4 * std::sqrt(p0 * (1 - p0) / n) + 1e-5) << mean;
  }
}

TEST(SensorNoise, MeanIsKeptAndVarianceIsShotPlusRead) {
  // Var[x'] = x / L + (sigma_r / L)^2 around E[x'] = x.
  for (const auto& [L, read] : {std::pair{20.0, 0.0}, std::pair{20.0, 3.0}, std::pair{2000.0, 5.0}}) {
    SensorNoise noise;
    noise.light_level = L;
    noise.read_noise_e = read;
    const float x = 0.4f;
    const int n = 60000;
    double s = 0, s2 = 0;
    for (int p = 0; p < n; ++p) {
      float rgb[3] = {x, x, x};
      ApplySensorNoise(noise, 1, 2, static_cast<std::uint64_t>(p), rgb);
      s += rgb[1], s2 += rgb[1] * rgb[1];
    }
    const double m = s / n, var = s2 / n - m * m;
    const double expected = x / L + (read / L) * (read / L);
    EXPECT_NEAR(m, x, 4 * std::sqrt(expected / n)) << L << " " << read;
    EXPECT_NEAR(var, expected, 0.03 * expected) << L << " " << read;
  }
}

TEST(SensorNoise, SeededByFrameAndPixel) {
  SensorNoise noise;
  noise.light_level = 30.0;
  noise.read_noise_e = 2.0;
  auto draw = [&](std::uint64_t seed, std::uint64_t frame, std::uint64_t pixel) {
    float rgb[3] = {0.3f, 0.5f, 0.7f};
    ApplySensorNoise(noise, seed, frame, pixel, rgb);
    return std::array<float, 3>{rgb[0], rgb[1], rgb[2]};
  };
  EXPECT_EQ(draw(1, 2, 3), draw(1, 2, 3));
  EXPECT_NE(draw(1, 2, 3), draw(1, 2, 4));
  EXPECT_NE(draw(1, 2, 3), draw(1, 3, 3));
  EXPECT_NE(draw(1, 2, 3), draw(2, 2, 3));
}

}  // namespace
}  // namespace eyecatch::render::internal
