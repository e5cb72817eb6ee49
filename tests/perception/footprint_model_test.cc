// The cap fit's per-pixel model: the batch kernel gives the same bits as the model of one footprint
// (whichever copy, AVX-512, AVX2 or baseline, the machine runs), and the cheap in/out test never
// decides a footprint that the model would not give exactly 1 or 0.

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/random.h"
#include "perception/cap_fit.h"
#include "perception/internal/footprint_model.h"

namespace eyecatch::perception::internal {
namespace {

struct Case {
  Eigen::Vector3d axis;
  double rho;
  std::vector<Eigen::Vector3d> c, du, dv;
};

// Footprints like a camera's (axes across the ray, a pixel's size, some shear) scattered around the
// edge of a cap, with the degenerate ones: on the axis, behind it, a point footprint.
Case RandomCase(std::uint64_t seed) {
  RandomStream rng(seed, StreamPurpose::kTest, {seed});
  Case k;
  k.axis = Eigen::Vector3d(1.0, rng.Uniform() - 0.5, rng.Uniform() - 0.5).normalized();
  k.rho = 0.002 + 0.5 * rng.Uniform() * rng.Uniform();
  const double pixel = k.rho * (0.02 + rng.Uniform());
  Eigen::Vector3d t1 = k.axis.unitOrthogonal(), t2 = k.axis.cross(t1);
  for (int i = 0; i < 203; ++i) {
    const double phi = k.rho + (rng.Uniform() - 0.5) * 8.0 * pixel, turn = 2.0 * kPi * rng.Uniform();
    Eigen::Vector3d c = std::cos(phi) * k.axis + std::sin(phi) * (std::cos(turn) * t1 + std::sin(turn) * t2);
    if (i == 0) c = k.axis;
    if (i == 1) c = -k.axis;
    const Eigen::Vector3d u = c.unitOrthogonal(), v = c.cross(u);
    const double shear = 0.3 * (rng.Uniform() - 0.5), scale = i == 2 ? 0.0 : pixel * (0.5 + rng.Uniform());
    // In float, as the detector's pixel table holds them, so every path below sees the same numbers.
    k.c.push_back(c.cast<float>().cast<double>());
    k.du.push_back((scale * u).cast<float>().cast<double>());
    k.dv.push_back((scale * (v + shear * u)).cast<float>().cast<double>());
  }
  return k;
}

TEST(FootprintModel, TheBatchGivesTheBitsOfOneAtATime) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Case k = RandomCase(seed);
    const CapTerms cap(k.axis, k.rho);
    Footprints in;
    for (std::size_t i = 0; i < k.c.size(); ++i) in.push_back(k.c[i], k.du[i], k.dv[i]);
    FootprintModels out;
    EvaluateFootprints(cap, in, &out);
    ASSERT_EQ(out.alpha.size(), k.c.size());
    int straddling = 0;
    for (std::size_t i = 0; i < k.c.size(); ++i) {
      const FootprintResult r = FootprintModel(cap, k.c[i].x(), k.c[i].y(), k.c[i].z(), k.du[i].x(), k.du[i].y(),
                                               k.du[i].z(), k.dv[i].x(), k.dv[i].y(), k.dv[i].z());
      // Bit for bit (EXPECT_EQ on doubles is exact): the same operations in the same order.
      EXPECT_EQ(out.alpha[i], r.alpha) << "seed " << seed << ", footprint " << i;
      EXPECT_EQ(out.grad0[i], r.grad[0]);
      EXPECT_EQ(out.grad1[i], r.grad[1]);
      EXPECT_EQ(out.grad2[i], r.grad[2]);
      EXPECT_EQ(out.f[i], r.f);
      EXPECT_GE(r.alpha, 0.0);
      EXPECT_LE(r.alpha, 1.0);
      straddling += r.f > 0.0;
    }
    EXPECT_GT(straddling, 20) << "seed " << seed;  // the set does test the edge, not only the far sides
  }
}

TEST(FootprintModel, TheInOutTestDecidesOnlyWhatTheModelGivesExactly) {
  int decided = 0, total = 0;
  for (std::uint64_t seed = 100; seed < 160; ++seed) {
    const Case k = RandomCase(seed);
    const CapTerms cap(k.axis, k.rho);
    Footprints in;
    std::vector<double> reach;
    for (std::size_t i = 0; i < k.c.size(); ++i) {
      in.push_back(k.c[i], k.du[i], k.dv[i]);
      reach.push_back(static_cast<float>(k.du[i].norm() + k.dv[i].norm()));
    }
    std::vector<std::int32_t> side;
    FootprintSides(cap, in, reach, &side);
    for (std::size_t i = 0; i < k.c.size(); ++i, ++total) {
      EXPECT_EQ(side[i], FootprintSide(cap, k.c[i].x(), k.c[i].y(), k.c[i].z(), reach[i]));
      if (side[i] == 0) continue;
      ++decided;
      // The footprint's own model, and the pixel's as the fit computes it (split into sub-pixels on a
      // small cap).
      const FootprintResult r = FootprintModel(cap, k.c[i].x(), k.c[i].y(), k.c[i].z(), k.du[i].x(), k.du[i].y(),
                                               k.du[i].z(), k.dv[i].x(), k.dv[i].y(), k.dv[i].z());
      const double expected = side[i] > 0 ? 1.0 : 0.0;
      EXPECT_EQ(r.alpha, expected) << "seed " << seed << ", footprint " << i;
      EXPECT_EQ(r.f, 0.0);
      const CoverageSample px{k.c[i].cast<float>(), k.du[i].cast<float>(), k.dv[i].cast<float>(), 1.0f, 0.0f, false,
                              static_cast<float>(reach[i])};
      EXPECT_EQ(CapCoverage(px, k.axis, k.rho), expected) << "seed " << seed << ", footprint " << i;
    }
  }
  // Most footprints here lie within 4 pixels of the edge: the test spares the model for many of them.
  EXPECT_GT(decided, total / 4);
  EXPECT_LT(decided, total);
}

}  // namespace
}  // namespace eyecatch::perception::internal
