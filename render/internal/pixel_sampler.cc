#include "render/internal/pixel_sampler.h"

#include <cmath>
#include <numeric>

#include "core/check.h"
#include "core/float_math.h"
#include "core/random.h"

namespace eyecatch::render::internal {
namespace {

EYECATCH_SIMD_CLONES
void Keys(std::size_t n, const std::uint32_t* __restrict pixel, std::uint32_t k0, std::uint32_t k1, float spp,
          std::uint32_t* __restrict key, float* __restrict rotation) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t h = fmath::Hash32(pixel[i] ^ k0);
    key[i] = h;
    rotation[i] = static_cast<float>(static_cast<std::int32_t>(fmath::ToUnit(fmath::Hash32(h + k1)) * spp));
  }
}

EYECATCH_SIMD_CLONES
void Samples(std::size_t n, const std::uint32_t* __restrict key, const float* __restrict rotation, std::uint32_t salt,
             std::uint32_t k1, float sx, float sy, float inv_grid, bool stratified, float time_base, float spp,
             float* __restrict jx, float* __restrict jy, float* __restrict tau) {
  const float inv_spp = 1.0f / spp;
  for (std::size_t i = 0; i < n; ++i) {
    // One hash gives the jitter (16 bits each: 1/65536 of a stratum), a second the time.
    const std::uint32_t h = fmath::Hash32(key[i] ^ salt);
    const float u0 = static_cast<float>(h & 0xffffu) * 0x1.0p-16f;
    const float u1 = static_cast<float>(h >> 16) * 0x1.0p-16f;
    const float u2 = fmath::ToUnit(fmath::Hash32(h ^ k1));
    float stratum = time_base + rotation[i];
    stratum = fmath::Select(stratum >= spp, stratum - spp, stratum);
    jx[i] = fmath::Select(stratified, (sx + u0) * inv_grid, u0);
    jy[i] = fmath::Select(stratified, (sy + u1) * inv_grid, u1);
    // (stratum + u2) / spp can round up to 1 for the last stratum: keep tau below 1.
    const float t = (stratum + u2) * inv_spp;
    tau[i] = fmath::Select(t < 1.0f, t, 0x1.fffffep-1f);
  }
}

}  // namespace

PixelSampler::PixelSampler(std::uint64_t seed, std::uint64_t frame, int samples_per_pixel)
    : spp_(samples_per_pixel) {
  EYECATCH_CHECK(spp_ >= 1, "samples per pixel");
  const int g = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp_))));
  grid_ = g * g == spp_ ? g : 0;
  time_stride_ = 1;
  for (int s = static_cast<int>(spp_ * 0.618) | 1; s < 4 * spp_ + 3; s += 2) {
    if (std::gcd(s, spp_) == 1) {
      time_stride_ = s;
      break;
    }
  }
  const std::uint64_t key =
      HashKey(seed ^ (static_cast<std::uint64_t>(StreamPurpose::kPixelSample) << 56), {frame});
  k0_ = static_cast<std::uint32_t>(key);
  k1_ = static_cast<std::uint32_t>(key >> 32);
}

void PixelSampler::PixelKeys(std::span<const std::uint32_t> pixel, std::span<std::uint32_t> key,
                             std::span<float> rotation) const {
  EYECATCH_CHECK(key.size() >= pixel.size() && rotation.size() >= pixel.size(), "sampler arguments");
  Keys(pixel.size(), pixel.data(), k0_, k1_, static_cast<float>(spp_), key.data(), rotation.data());
}

void PixelSampler::Generate(int sample, std::span<const std::uint32_t> key, std::span<const float> rotation,
                            std::span<float> jx, std::span<float> jy, std::span<float> tau) const {
  EYECATCH_CHECK(sample >= 0 && sample < spp_ && rotation.size() >= key.size() && jx.size() >= key.size() &&
                     jy.size() >= key.size() && tau.size() >= key.size(),
                 "sampler arguments");
  const bool stratified = grid_ > 0;
  const int g = stratified ? grid_ : 1;
  const auto time_base = static_cast<float>((static_cast<long long>(sample) * time_stride_) % spp_);
  const std::uint32_t salt = fmath::Hash32(static_cast<std::uint32_t>(sample) ^ k1_);
  Samples(key.size(), key.data(), rotation.data(), salt, k1_, static_cast<float>(sample % g),
          static_cast<float>(sample / g), 1.0f / static_cast<float>(g), stratified, time_base,
          static_cast<float>(spp_), jx.data(), jy.data(), tau.data());
}

}  // namespace eyecatch::render::internal
