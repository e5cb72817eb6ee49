#pragma once
// Single-precision elementary functions for batch loops (the camera models' ray batches, the
// renderer's sampler): plain arithmetic with no libm calls and no data-dependent branches, so a loop
// over them vectorises, and every machine and every vector width computes the very same bits (IEEE
// add, multiply, divide and sqrt are correctly rounded; the build forbids FMA contraction and
// fast-math). Accuracy is that of float: a few ulp over the documented ranges.
//
// EYECATCH_SIMD_CLONES marks a batch kernel for function multi-versioning: GCC and Clang compile an
// AVX-512, an AVX2 and a baseline copy and pick one at load time. The copies give identical results
// (same operations, same order, no contraction), only faster.

#include <bit>
#include <cmath>
#include <cstdint>

// Not under AddressSanitizer: with clang 14's, a CPU without AVX-512 ran the AVX-512 copy (SIGILL in
// the renderer's tiles). GCC says it is on with __SANITIZE_ADDRESS__, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define EYECATCH_NO_SIMD_CLONES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define EYECATCH_NO_SIMD_CLONES 1
#endif
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(EYECATCH_NO_SIMD_CLONES)
#define EYECATCH_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define EYECATCH_SIMD_CLONES
#endif

namespace eyecatch::fmath {

// Bitwise select and sign flip: what a vector blend does, spelled so that every vectoriser sees it.
inline float Select(bool take_a, float a, float b) {
  const std::uint32_t m = 0u - static_cast<std::uint32_t>(take_a);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & m) | (std::bit_cast<std::uint32_t>(b) & ~m));
}
inline float FlipSign(bool flip, float a) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(a) ^ (static_cast<std::uint32_t>(flip) << 31));
}

// min and max as selects (std::min and std::max are branches to the compiler, which may then move
// work into the branches and give up vectorising).
inline float Min(float a, float b) { return Select(a < b, a, b); }
inline float Max(float a, float b) { return Select(a > b, a, b); }
inline float Clamp(float x, float lo, float hi) { return Min(Max(x, lo), hi); }
inline std::int32_t SelectInt(bool take_a, std::int32_t a, std::int32_t b) {
  const std::int32_t m = -static_cast<std::int32_t>(take_a);
  return (a & m) | (b & ~m);
}

// Round to the nearest integer (ties away from zero) for |x| < 2^22.
inline float RoundNear(float x) { return static_cast<float>(static_cast<std::int32_t>(x + std::copysign(0.5f, x))); }

// sin and cos of x for |x| <= 1e4: Cody-Waite reduction by pi/2 in three parts, then polynomials on
// [-pi/4, pi/4] (near-minimax fits, errors 1.3e-8 and 1.0e-9 before float rounding) and the
// quadrant's signs.
inline void SinCos(float x, float* s, float* c) {
  constexpr float kTwoOverPi = 0.636619772367581343f;
  constexpr float kP1 = 1.5703125f, kP2 = 4.837512969970703125e-4f, kP3 = 7.54978995489188216e-8f;
  const float n = RoundNear(x * kTwoOverPi);
  const float r = ((x - n * kP1) - n * kP2) - n * kP3;
  const float r2 = r * r;
  const float sp = r + r * r2 * (-1.666666404e-01f + r2 * (8.332720324e-03f + r2 * -1.958693671e-04f));
  const float cp = 1.0f - 0.5f * r2 + r2 * r2 * (4.166666427e-02f + r2 * (-1.388834898e-03f + r2 * 2.455842225e-05f));
  const std::int32_t q = static_cast<std::int32_t>(n) & 3;
  const bool odd = (q & 1) != 0;
  *s = FlipSign((q & 2) != 0, Select(odd, cp, sp));
  *c = FlipSign(((q + 1) & 2) != 0, Select(odd, sp, cp));
}

// e^x for x in [-87, 88]: x = n ln2 + r with |r| <= ln2 / 2, a degree-6 polynomial for e^r (a
// near-minimax fit, relative error 2e-8 before float rounding), and 2^n from the exponent bits.
inline float Exp(float x) {
  constexpr float kLog2e = 1.44269504088896341f;
  constexpr float kLn2Hi = 0.693145751953125f, kLn2Lo = 1.42860682030941723e-6f;
  const float n = RoundNear(x * kLog2e);
  const float r = (x - n * kLn2Hi) - n * kLn2Lo;
  const float p = 1.0f + r + r * r * (5.000000868e-01f + r * (1.666669732e-01f + r * (4.166740729e-02f + r * (8.350534496e-03f + r * 1.375874887e-03f))));
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
  return p * std::bit_cast<float>(bits);
}

// A 32-bit integer hash with good avalanche (two multiply-xorshift rounds), for per-sample random
// numbers in vectorised loops; in [0, 1) with 24 bits via ToUnit.
inline std::uint32_t Hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
inline float ToUnit(std::uint32_t h) { return static_cast<float>(h >> 8) * 0x1.0p-24f; }

}  // namespace eyecatch::fmath
