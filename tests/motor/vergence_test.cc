// Vergence (motor/vergence.h): a first-order lag in inverse depth, held between the near point and
// parallel lines of sight; the other eye's line of sight through the point at the vergence depth.

#include "motor/vergence.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace eyecatch::motor {
namespace {

TEST(Vergence, FollowsItsTargetAsAFirstOrderLagInInverseDepth) {
  VergenceOptions o;
  o.time_constant_s = 0.2;
  Vergence v(o, 4.0);
  // One time constant in steps of 10 ms: 1 - 1/e of the way from 1/4 to 1/1 (1/m).
  for (int k = 0; k < 20; ++k) v.Step(1.0, 0.01);
  EXPECT_NEAR(1.0 / v.depth_m(), 1.0 + (0.25 - 1.0) * std::exp(-1.0), 1e-12);
  // The way back takes as long: the same share of the step in inverse depth.
  Vergence back(o, 1.0);
  for (int k = 0; k < 10; ++k) back.Step(4.0, 0.02);
  EXPECT_NEAR(1.0 / back.depth_m(), 0.25 + (1.0 - 0.25) * std::exp(-1.0), 1e-12);
}

TEST(Vergence, StaysBetweenTheNearPointAndParallel) {
  VergenceOptions o;
  o.time_constant_s = 0.0;
  o.near_m = 0.1;
  Vergence v(o, 0.02);
  EXPECT_DOUBLE_EQ(v.depth_m(), 0.1);
  v.Step(0.05, 0.01);
  EXPECT_DOUBLE_EQ(v.depth_m(), 0.1);
  v.Step(std::numeric_limits<double>::infinity(), 0.01);
  EXPECT_TRUE(std::isinf(v.depth_m()));
  v.Step(2.0, 0.01);
  EXPECT_DOUBLE_EQ(v.depth_m(), 2.0);
}

TEST(Vergence, TheOtherEyeLooksAtTheDominantOnesPointAtThatDepth) {
  const Eigen::Vector3d right(0, -0.0315, 1.6), left(0, 0.0315, 1.6);
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.2, -0.1).normalized();
  const Eigen::Vector3d d = OtherEyeDirection(right, dir, left, 1.5);
  const Eigen::Vector3d fixation = right + 1.5 * dir;
  EXPECT_LT((left + (fixation - left).norm() * d - fixation).norm(), 1e-12);
  EXPECT_NEAR(d.norm(), 1.0, 1e-15);
  // At infinity the lines of sight are parallel.
  EXPECT_LT((OtherEyeDirection(right, dir, left, std::numeric_limits<double>::infinity()) - dir).norm(), 1e-15);
}

}  // namespace
}  // namespace eyecatch::motor
