#include <gtest/gtest.h>

#include "motor/submovement.h"

namespace eyecatch::motor {
namespace {

TEST(SubmovementSequence, SuperpositionReachesTheLastDestinationExactly) {
  SubmovementSequence<3> s(Eigen::Vector3d(0, 0, 0));
  s.MoveTo(0.0, 0.4, Eigen::Vector3d(1, 0, 0));
  // A correction while the first is under way: b = new destination - previous destination (Eq. 3).
  const auto& second = s.MoveTo(0.2, 0.4, Eigen::Vector3d(1, 0.5, 0.2));
  EXPECT_EQ(second.b, Eigen::Vector3d(0, 0.5, 0.2));
  EXPECT_EQ(s.Position(0.61), Eigen::Vector3d(1, 0.5, 0.2));
  EXPECT_EQ(s.Position(5.0), s.destination());
  EXPECT_TRUE(s.Moving(0.3));
  EXPECT_FALSE(s.Moving(0.7));
  // Velocity is the sum of the bells.
  EXPECT_NEAR(s.Velocity(0.2).x(), 1.875 / 0.4, 1e-12);
  EXPECT_NEAR((s.Velocity(0.4) - Eigen::Vector3d(0, 0.5, 0.2) * 1.875 / 0.4).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace eyecatch::motor
