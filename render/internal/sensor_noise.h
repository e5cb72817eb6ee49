#pragma once
// The eye's sensor in dim light: photon shot noise and read noise, in photo-electrons. A pixel of
// linear value x (1 = white) collects, per colour channel, N ~ Poisson(x L) electrons, where the
// light level L is the electron count at white; read noise adds n_r ~ Normal(0, sigma_r^2); a gain of
// 1 / L brings the mean back (an auto-exposed eye: dim light costs signal-to-noise, not brightness):
//   x' = (N + n_r) / L,    E[x'] = x,    Var[x'] = x / L + (sigma_r / L)^2.
// The numbers come from RandomStream(seed, kSensorNoise, {frame, pixel}): seeded by where, not who.

#include <cstdint>

#include "core/random.h"

namespace eyecatch::render::internal {

struct SensorNoise {
  double light_level = 0.0;   // electrons at white; 0 = a noiseless sensor
  double read_noise_e = 0.0;  // electrons RMS
  bool enabled() const { return light_level > 0.0; }
};

// An exact Poisson draw: multiplication of uniforms below mean 10, Hormann's transformed rejection
// (PTRS, 1993) above.
std::int64_t SamplePoisson(double mean, RandomStream& rng);

// Applies the noise to one pixel's linear RGB in place.
void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, std::uint64_t frame, std::uint64_t pixel,
                      float* rgb);

}  // namespace eyecatch::render::internal
