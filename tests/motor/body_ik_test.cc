#include <gtest/gtest.h>

#include "motor/body_ik.h"

namespace eyecatch::motor {
namespace {

using scenes::Side;

TEST(BodyIk, ReachesReachableTargetsWithinLimits) {
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  const scenes::JointVector q0 = body.rest();
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(0.45, -0.25, 1.25), Eigen::Vector3d(0.3, -0.4, 1.5),
                                       Eigen::Vector3d(0.55, -0.1, 1.0), Eigen::Vector3d(0.35, 0.1, 1.3)}) {
    const IkResult r = SolvePalmIk(body, q0, Side::kRight, target, IkOptions{});
    EXPECT_LT(r.error_m, 1e-3) << target.transpose();
    EXPECT_TRUE((r.q.array() >= body.lower_limits().array() - 1e-12).all());
    EXPECT_TRUE((r.q.array() <= body.upper_limits().array() + 1e-12).all());
  }
}

TEST(BodyIk, AnUnreachableTargetIsApproachedNotReached) {
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  const IkResult r = SolvePalmIk(body, body.rest(), Side::kRight, Eigen::Vector3d(2.0, -0.2, 1.3), IkOptions{});
  EXPECT_GT(r.error_m, 0.5);
  const Eigen::Vector3d palm = body.PalmPosition_W(body.ForwardKinematics(r.q), Side::kRight);
  EXPECT_GT(palm.x(), 0.5);  // it reaches out toward it
}

}  // namespace
}  // namespace eyecatch::motor
