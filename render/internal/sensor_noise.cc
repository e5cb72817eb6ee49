#include "render/internal/sensor_noise.h"

#include <algorithm>
#include <cmath>

namespace eyecatch::render::internal {

std::int64_t SamplePoisson(double mean, RandomStream& rng) {
  if (!(mean > 0.0)) return 0;
  if (mean < 10.0) {
    const double limit = std::exp(-mean);
    std::int64_t k = 0;
    double prod = rng.Uniform();
    while (prod > limit) {
      ++k;
      prod *= rng.Uniform();
    }
    return k;
  }
  // PTRS: a transformed-rejection sampler with a squeeze, exact for mean >= 10.
  const double smu = std::sqrt(mean);
  const double b = 0.931 + 2.53 * smu;
  const double a = -0.059 + 0.02483 * b;
  const double inv_alpha = 1.1239 + 1.1328 / (b - 3.4);
  const double vr = 0.9277 - 3.6224 / (b - 2.0);
  const double log_mean = std::log(mean);
  for (;;) {
    const double u = rng.Uniform() - 0.5;
    const double v = rng.Uniform();
    const double us = 0.5 - std::abs(u);
    const double k = std::floor((2.0 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= vr) return static_cast<std::int64_t>(k);
    if (k < 0.0 || (us < 0.013 && v > us)) continue;
    if (std::log(v) + std::log(inv_alpha) - std::log(a / (us * us) + b) <= -mean + k * log_mean - std::lgamma(k + 1.0)) {
      return static_cast<std::int64_t>(k);
    }
  }
}

void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, std::uint64_t frame, std::uint64_t pixel,
                      float* rgb) {
  RandomStream rng(seed, StreamPurpose::kSensorNoise, {frame, pixel});
  const double L = noise.light_level;
  for (int c = 0; c < 3; ++c) {
    const double x = std::max(0.0, static_cast<double>(rgb[c]));
    double electrons = static_cast<double>(SamplePoisson(x * L, rng));
    if (noise.read_noise_e > 0.0) electrons += noise.read_noise_e * rng.Normal();
    rgb[c] = static_cast<float>(electrons / L);
  }
}

}  // namespace eyecatch::render::internal
