#include <gtest/gtest.h>

#include "sim/batch.h"
#include "sim/internal/batch_report.h"

namespace eyecatch::sim {
namespace {

TEST(WilsonInterval, MatchesTheClosedForm) {
  // 8 of 10: centre (0.8 + 1.92/10) / 1.384, half 1.96 sqrt(0.016 + 0.0096) / 1.384 (z = 1.96).
  const Proportion p = WilsonInterval(8, 10, 1.96);
  EXPECT_NEAR(p.lo, 0.4902, 1e-4);
  EXPECT_NEAR(p.hi, 0.9433, 1e-4);
  const Proportion all = WilsonInterval(20, 20);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_GT(all.lo, 0.8);
}

TEST(Shard, ParsesAndSlicesDisjointly) {
  EXPECT_THROW(Shard::Parse("3/3", "x"), std::exception);
  EXPECT_THROW(Shard::Parse("1", "x"), std::exception);
  EXPECT_THROW(Shard::Parse("-1/2", "x"), std::exception);
  EXPECT_THROW(Shard::Parse("1/2x", "x"), std::exception);
  int covered = 0;
  for (int i = 0; i < 7; ++i) {
    const Shard s = Shard::Parse(std::to_string(i) + "/7", "x");
    EXPECT_EQ(s.Begin(10), covered);
    covered = s.End(10);
  }
  EXPECT_EQ(covered, 10);
}

}  // namespace
}  // namespace eyecatch::sim
