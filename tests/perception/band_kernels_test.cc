// The edge band's batch kernels against their definitions: the ring median by sorting (ties to the
// first in row order, too few values to none), and the unmixing against the same expressions written
// with Eigen::Vector3f (bit for bit) and against a known mixture (alpha recovered).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "core/random.h"
#include "perception/internal/band_kernels.h"

namespace eyecatch::perception::internal {
namespace {

TEST(BandKernels, BoxMedianPicksTheMedianFirstInRowOrder) {
  RandomStream rng(7, StreamPurpose::kTest, {1});
  const int w = 19, h = 13;  // the grid; centres keep their boxes inside it
  int ties = 0, none = 0, evens = 0;
  for (int round = 0; round < 200; ++round) {
    // Few distinct values, so that ties are common; about a third of the cells hold no ring pixel.
    std::vector<float> grid(static_cast<std::size_t>(w) * h);
    for (float& v : grid) v = rng.Uniform() < 0.35 ? INFINITY : static_cast<float>(std::floor(6.0 * rng.Uniform()));
    std::vector<std::int32_t> centres;
    for (int y = 1; y + 1 < h; ++y) {
      for (int x = 1; x + 1 < w; ++x) centres.push_back(y * w + x);
    }
    std::vector<std::int32_t> pick(centres.size());
    BoxMedianPicks(grid.data(), w, centres, pick.data());
    for (std::size_t q = 0; q < centres.size(); ++q) {
      std::vector<float> box;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) box.push_back(grid[centres[q] + dy * w + dx]);
      }
      std::vector<float> finite;
      for (float v : box) {
        if (std::isfinite(v)) finite.push_back(v);
      }
      int expected = -1;
      if (finite.size() >= 3) {
        std::sort(finite.begin(), finite.end());
        const float median = finite[finite.size() / 2];
        expected = static_cast<int>(std::find(box.begin(), box.end(), median) - box.begin());
        ties += std::count(box.begin(), box.end(), median) > 1;
        evens += finite.size() % 2 == 0;
      } else {
        ++none;
      }
      ASSERT_EQ(pick[q], expected) << "round " << round << ", centre " << centres[q];
    }
  }
  // The cases that matter were met.
  EXPECT_GT(ties, 1000);
  EXPECT_GT(none, 100);
  EXPECT_GT(evens, 1000);
}

TEST(BandKernels, FirstRingBoxIsTheFirstProbeOutwardsWithThreeRingPixels) {
  RandomStream rng(5, StreamPurpose::kTest, {3});
  const int w = 23, h = 17, pad = 2, stride = w + 2 * pad;
  int found = 0, missed = 0, at_centroid = 0;
  for (int round = 0; round < 50; ++round) {
    std::vector<std::int32_t> counts(static_cast<std::size_t>(stride) * (h + 2 * pad));
    for (auto& c : counts) c = static_cast<std::int32_t>(std::floor(5.0 * rng.Uniform()));
    const Eigen::Vector2d centroid(w * rng.Uniform(), h * rng.Uniform());
    std::vector<RegionPixel> pixels;
    for (int k = 0; k < 64; ++k) {
      pixels.push_back({static_cast<std::int32_t>(w * rng.Uniform()), static_cast<std::int32_t>(h * rng.Uniform())});
    }
    pixels.push_back({static_cast<std::int32_t>(centroid.x()), static_cast<std::int32_t>(centroid.y())});
    const Eigen::Vector2d on(std::floor(centroid.x()), std::floor(centroid.y()));
    std::vector<std::int32_t> centre(pixels.size());
    FirstRingBoxes(pixels, on, counts.data(), stride, pad, w, h, centre.data());  // the last pixel on it
    std::vector<std::int32_t> centre_off(pixels.size());
    FirstRingBoxes(pixels, centroid, counts.data(), stride, pad, w, h, centre_off.data());
    for (int which = 0; which < 2; ++which) {
      const Eigen::Vector2d& c = which == 0 ? on : centroid;
      const std::vector<std::int32_t>& got = which == 0 ? centre : centre_off;
      for (std::size_t k = 0; k < pixels.size(); ++k) {
        // The definition: Eigen's normalisation, std::lround, the first box that holds 3.
        Eigen::Vector2d out = Eigen::Vector2d(pixels[k].x, pixels[k].y) - c;
        if (!(out.norm() > 1e-9)) ++at_centroid;
        out = out.norm() > 1e-9 ? Eigen::Vector2d(out.normalized()) : Eigen::Vector2d::Zero();
        int expected = -1;
        for (double step = 1.5; step <= 5.01 && expected < 0; step += 0.5) {
          const long px = std::lround(pixels[k].x + step * out.x()), py = std::lround(pixels[k].y + step * out.y());
          if (px < -1 || py < -1 || px > w || py > h) continue;
          const int i = static_cast<int>((py + pad) * stride + px + pad);
          if (counts[i] >= 3) expected = i;
        }
        (expected < 0 ? missed : found) += 1;
        ASSERT_EQ(got[k], expected) << "round " << round << ", pixel " << k;
      }
    }
  }
  EXPECT_GT(found, 1000);
  EXPECT_GT(missed, 10);
  EXPECT_GT(at_centroid, 10);
}

TEST(BandKernels, UnmixGivesTheBitsOfTheEigenExpressionsAndRecoversAMixture) {
  RandomStream rng(11, StreamPurpose::kTest, {2});
  const Eigen::Vector3f c = Eigen::Vector3f(0.9f, 0.35f, 0.1f).normalized();
  ColourPlanes p, g;
  std::vector<float> truth;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3f bg(static_cast<float>(rng.Uniform()), static_cast<float>(rng.Uniform()),
                             static_cast<float>(rng.Uniform()));
    const float a = static_cast<float>(rng.Uniform()), brightness = static_cast<float>(0.2 + rng.Uniform());
    p.push_back(a * brightness * c + (1.0f - a) * bg);
    // Every tenth background has the ball's colour, and another tenth is zero (what the coverage
    // passes for a pixel with none): nothing to unmix against.
    g.push_back(i % 10 == 0 ? Eigen::Vector3f(0.5f * c) : i % 10 == 5 ? Eigen::Vector3f::Zero() : bg);
    truth.push_back(a);
  }
  std::vector<float> alpha(p.size()), ball(p.size());
  std::vector<std::uint8_t> ok(p.size());
  Unmix(c, p, g, alpha.data(), ball.data(), ok.data());
  int unmixed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3f pi(p.r[i], p.g[i], p.b[i]), gi(g.r[i], g.g[i], g.b[i]);
    const float cg = c.dot(gi), gg = gi.squaredNorm(), det = gg - cg * cg;
    ASSERT_EQ(ok[i] != 0, det > 1e-4f * gg) << i;
    if (i % 10 == 0 || i % 10 == 5) {
      ASSERT_FALSE(ok[i]) << i;
    }
    if (!ok[i]) continue;
    const float beta = (gi.dot(pi) - cg * c.dot(pi)) / det;
    EXPECT_EQ(alpha[i], 1.0f - beta) << i;
    EXPECT_EQ(ball[i], c.dot(pi) - beta * cg) << i;
    // Well conditioned (the background far from the ball's colour): the mixture's share comes back.
    if (det > 0.05f * gg) {
      EXPECT_NEAR(alpha[i], truth[i], 1e-4f) << i;
      ++unmixed;
    }
  }
  EXPECT_GT(unmixed, 300);
}

}  // namespace
}  // namespace eyecatch::perception::internal
