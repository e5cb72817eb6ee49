#include "render/internal/pixel_sampler.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

namespace eyecatch::render::internal {
namespace {

struct Samples {
  std::vector<float> jx, jy, tau;
};

// All samples of the given pixels, pixel by pixel.
std::vector<Samples> Draw(const PixelSampler& s, const std::vector<std::uint32_t>& pixels) {
  const std::size_t n = pixels.size();
  std::vector<std::uint32_t> key(n);
  std::vector<float> rotation(n);
  s.PixelKeys(pixels, key, rotation);
  std::vector<Samples> out(n);
  for (int k = 0; k < s.samples_per_pixel(); ++k) {
    std::vector<float> jx(n), jy(n), tau(n);
    s.Generate(k, key, rotation, jx, jy, tau);
    for (std::size_t i = 0; i < n; ++i) out[i].jx.push_back(jx[i]), out[i].jy.push_back(jy[i]), out[i].tau.push_back(tau[i]);
  }
  return out;
}

TEST(PixelSampler, DependsOnlyOnSeedFramePixelAndSample) {
  const PixelSampler s(7, 3, 4);
  // The same pixel in batches of different neighbours and order gives the same samples.
  const auto a = Draw(s, {10, 11, 12, 500});
  const auto b = Draw(s, {500, 9, 12});
  EXPECT_EQ(a[3].jx, b[0].jx);
  EXPECT_EQ(a[3].tau, b[0].tau);
  EXPECT_EQ(a[2].jy, b[2].jy);
  EXPECT_NE(a[0].jx, a[1].jx);
  // Another frame or seed: other samples.
  EXPECT_NE(Draw(PixelSampler(7, 4, 4), {500})[0].jx, a[3].jx);
  EXPECT_NE(Draw(PixelSampler(8, 3, 4), {500})[0].jx, a[3].jx);
}

TEST(PixelSampler, StratifiesPositionAndTime) {
  for (int spp : {1, 4, 9, 16, 6}) {
    const PixelSampler s(1, 0, spp);
    std::vector<std::uint32_t> pixels(300);
    std::iota(pixels.begin(), pixels.end(), 1000u);
    const int g = static_cast<int>(std::lround(std::sqrt(spp)));
    for (const Samples& p : Draw(s, pixels)) {
      std::vector<int> position(spp, 0), time(spp, 0);
      for (int k = 0; k < spp; ++k) {
        ASSERT_GE(p.jx[k], 0.0f);
        ASSERT_LT(p.jx[k], 1.0f);
        ASSERT_GE(p.tau[k], 0.0f);
        ASSERT_LT(p.tau[k], 1.0f);
        ++time[static_cast<int>(p.tau[k] * spp)];
        if (g * g == spp) ++position[static_cast<int>(p.jy[k] * g) * g + static_cast<int>(p.jx[k] * g)];
      }
      EXPECT_TRUE(std::all_of(time.begin(), time.end(), [](int c) { return c == 1; })) << spp;
      if (g * g == spp) {
        EXPECT_TRUE(std::all_of(position.begin(), position.end(), [](int c) { return c == 1; })) << spp;
      }
    }
  }
}

TEST(PixelSampler, TimeStrataAreNotTiedToPositionStrata) {
  // Over many pixels, position stratum 0 sees every time stratum about equally often.
  const PixelSampler s(1, 0, 4);
  std::vector<std::uint32_t> pixels(4000);
  std::iota(pixels.begin(), pixels.end(), 0u);
  std::vector<int> seen(4, 0);
  for (const Samples& p : Draw(s, pixels)) ++seen[static_cast<int>(p.tau[0] * 4)];
  for (int c : seen) EXPECT_NEAR(c, 1000, 120);
}

TEST(PixelSampler, JitterIsUniform) {
  const PixelSampler s(3, 1, 1);
  std::vector<std::uint32_t> pixels(20000);
  std::iota(pixels.begin(), pixels.end(), 0u);
  double m = 0, m2 = 0;
  for (const Samples& p : Draw(s, pixels)) m += p.jx[0], m2 += p.jx[0] * p.jx[0];
  m /= pixels.size();
  m2 /= pixels.size();
  EXPECT_NEAR(m, 0.5, 0.01);
  EXPECT_NEAR(m2 - m * m, 1.0 / 12, 0.003);
}

}  // namespace
}  // namespace eyecatch::render::internal
