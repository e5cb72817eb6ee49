#pragma once
// Where in its pixel and when in the exposure each sample looks. The numbers are a pure function of
// (seed, frame, pixel, sample): a frame key from core/random.h (HashKey of seed, purpose and frame),
// then per pixel and per sample 32-bit hashes (core/float_math.h), so that a pass over many pixels
// vectorises and any thread order gives the same samples.
//
// Positions are stratified on a g x g grid when spp = g^2 (else uniform); times are stratified in spp
// equal strata of [0, 1), and the strata are dealt to the samples in an order rotated per pixel, so
// that a position stratum does not always see the same part of the exposure (which would print the
// grid into motion blur).

#include <cstdint>
#include <span>

namespace eyecatch::render::internal {

class PixelSampler {
 public:
  PixelSampler(std::uint64_t seed, std::uint64_t frame, int samples_per_pixel);

  int samples_per_pixel() const { return spp_; }

  // Once per pixel (index y * width + x): its key and its rotation of the time strata.
  void PixelKeys(std::span<const std::uint32_t> pixel, std::span<std::uint32_t> key, std::span<float> rotation) const;

  // Sample `sample` of the pixels with these keys: jitter in [0, 1)^2 from the pixel's top-left
  // corner, and the time tau in [0, 1) (0 = shutter open).
  void Generate(int sample, std::span<const std::uint32_t> key, std::span<const float> rotation, std::span<float> jx,
                std::span<float> jy, std::span<float> tau) const;

 private:
  int spp_, grid_;       // grid_ = sqrt(spp) when spp is a square, else 0
  int time_stride_;      // coprime with spp: sample s takes stratum (s * stride + rotation) mod spp
  std::uint32_t k0_, k1_;
};

}  // namespace eyecatch::render::internal
