#include <gtest/gtest.h>

#include "core/rotation.h"
#include "motor/body_ik.h"

namespace eyecatch::motor {
namespace {

using scenes::Side;

bool WithinLimits(const scenes::Humanoid& body, const scenes::JointVector& q) {
  return (q.array() >= body.lower_limits().array() - 1e-12).all() && (q.array() <= body.upper_limits().array() + 1e-12).all();
}

const std::vector<Eigen::Vector3d>& ReachableTargets() {
  static const std::vector<Eigen::Vector3d> targets = {{0.45, -0.25, 1.25}, {0.3, -0.4, 1.5}, {0.55, -0.1, 1.0},
                                                       {0.35, 0.1, 1.3},    {0.4, -0.2, 1.6}, {0.2, -0.5, 1.2}};
  return targets;
}

TEST(BodyIk, ReachesReachableTargetsWithinOneMillimetreAndTheLimits) {
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  for (const Eigen::Vector3d& target : ReachableTargets()) {
    const Eigen::Vector3d shoulder = body.ShoulderPosition_W(body.ForwardKinematics(body.rest()), Side::kRight);
    for (IkJoints joints : {IkJoints::kArm, IkJoints::kTorsoAndArm}) {
      if (joints == IkJoints::kArm && (target - shoulder).norm() > 0.95 * body.ArmReach()) continue;
      const IkResult r = SolvePalmIk(body, body.rest(), Side::kRight, PalmTarget{target, std::nullopt}, IkOptions{}, joints);
      EXPECT_LT(r.error_m, 1e-3) << target.transpose();
      EXPECT_NEAR((body.PalmPosition_W(body.ForwardKinematics(r.q), Side::kRight) - target).norm(), r.error_m, 1e-12);
      EXPECT_TRUE(WithinLimits(body, r.q));
    }
    const IkResult r = SolveBodyIk(body, body.rest(), Side::kRight, PalmTarget{target, std::nullopt}, IkOptions{});
    EXPECT_LT(r.error_m, 1e-3) << target.transpose();
    EXPECT_TRUE(WithinLimits(body, r.q));
  }
}

TEST(BodyIk, TurnsThePalmWithoutGivingUpPosition) {
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  const Eigen::Vector3d target(0.45, -0.2, 1.25);
  // A catching palm (up and forward) is met; any other normal, met or not, never costs position.
  const Eigen::Vector3d catching = Eigen::Vector3d(0.5, 0.1, 0.85).normalized();
  const IkResult a = SolveBodyIk(body, body.rest(), Side::kRight, PalmTarget{target, catching}, IkOptions{});
  EXPECT_LT(a.error_m, 1e-3);
  EXPECT_LT(a.normal_error_rad, 0.02);
  EXPECT_NEAR(AngleBetween(body.PalmNormal_W(body.ForwardKinematics(a.q), Side::kRight), catching), a.normal_error_rad, 1e-12);
  EXPECT_TRUE(WithinLimits(body, a.q));
  const double start_error = [&](const Eigen::Vector3d& n) {
    return AngleBetween(body.PalmNormal_W(body.ForwardKinematics(body.rest()), Side::kRight), n);
  }(catching);
  EXPECT_LT(a.normal_error_rad, start_error);
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                   Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)}) {
    const IkResult r = SolveBodyIk(body, body.rest(), Side::kRight, PalmTarget{target, n}, IkOptions{});
    EXPECT_LT(r.error_m, 1e-3) << n.transpose();
    EXPECT_TRUE(WithinLimits(body, r.q));
  }
}

TEST(BodyIk, TheTorsoMovesOnlyWhenTheArmCannotReach) {
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  const IkResult near = SolveBodyIk(body, body.rest(), Side::kRight, PalmTarget{{0.45, -0.25, 1.25}, std::nullopt}, IkOptions{});
  EXPECT_NEAR(near.q.head<3>().norm(), 0.0, 1e-9);
  // 0.8 m from the shoulder (the arm is 0.65 m): the torso leans in.
  const Eigen::Vector3d far(0.75, -0.25, 1.2);
  const IkResult r = SolveBodyIk(body, body.rest(), Side::kRight, PalmTarget{far, std::nullopt}, IkOptions{});
  EXPECT_GT(r.q[scenes::kTorsoPitch], 0.05);
  EXPECT_LT(r.error_m, 1e-3);
  EXPECT_TRUE(WithinLimits(body, r.q));
}

TEST(BodyIk, FollowsAMovingTargetSmoothlyFromThePreviousPosture) {
  // Tick by tick from the previous posture (the report's blend): no jumps.
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  scenes::JointVector q = body.rest();
  const Eigen::Vector3d p0 = body.PalmPosition_W(body.ForwardKinematics(q), Side::kRight);
  const Eigen::Vector3d n0 = body.PalmNormal_W(body.ForwardKinematics(q), Side::kRight);
  const Eigen::Vector3d p1(0.45, -0.1, 1.45), n1 = Eigen::Vector3d(0.6, 0.0, 0.8);
  for (int k = 1; k <= 50; ++k) {
    const double a = k / 50.0;
    PalmTarget target{(1 - a) * p0 + a * p1, ((1 - a) * n0 + a * n1).normalized()};
    const IkResult r = SolveBodyIk(body, q, Side::kRight, target, IkOptions{});
    EXPECT_LT(r.error_m, 1e-3) << k;
    EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 0.2) << k;  // 20 ms ticks: under 10 rad/s per joint
    EXPECT_TRUE(WithinLimits(body, r.q));
    q = r.q;
  }
}

TEST(BodyIk, AnUnreachableTargetIsApproachedNotReached) {
  const scenes::Humanoid body{scenes::CharacterOptions{}};
  const IkResult r =
      SolvePalmIk(body, body.rest(), Side::kRight, PalmTarget{Eigen::Vector3d(2.0, -0.2, 1.3), std::nullopt}, IkOptions{});
  EXPECT_GT(r.error_m, 0.5);
  const Eigen::Vector3d palm = body.PalmPosition_W(body.ForwardKinematics(r.q), Side::kRight);
  EXPECT_GT(palm.x(), 0.5);  // it reaches out toward it
  EXPECT_TRUE(WithinLimits(body, r.q));
}

TEST(BodyIk, OptionsAreValidated) {
  std::string why;
  EXPECT_TRUE(IkOptions{}.IsValid(&why));
  IkOptions bad;
  bad.blend = 1.5;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace eyecatch::motor
