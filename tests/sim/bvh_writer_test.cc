// motion.bvh from link poses the humanoid's forward kinematics gives (no closed loop): a BVH reader's
// forward kinematics must put every joint, the palms and the head where the humanoid has them, for a
// turned and displaced character and postures across the joints' whole ranges.

#include "sim/bvh_writer.h"

#include <gtest/gtest.h>

#include "core/units.h"
#include "scenes/humanoid.h"
#include "tests/sim/bvh_reader.h"

namespace eyecatch::sim {
namespace {

using scenes::Humanoid;
using scenes::JointVector;

// BVH (X, Y, Z) in centimetres = the world's (y, z, x) in metres.
Eigen::Vector3d World(const Eigen::Vector3d& p_bvh_cm) { return Eigen::Vector3d(p_bvh_cm.z(), p_bvh_cm.x(), p_bvh_cm.y()) / 100; }

// Posture k: every joint somewhere in its range, different for each k (no randomness needed).
JointVector Posture(const Humanoid& body, int k) {
  JointVector q;
  for (int j = 0; j < scenes::kNumJoints; ++j) {
    const double a = std::fmod(0.37 * k + 0.23 * j + 0.1, 1.0);
    q[j] = body.lower_limits()[j] + a * (body.upper_limits()[j] - body.lower_limits()[j]);
  }
  return q;
}

TEST(MotionBvh, ForwardKinematicsOfTheFileIsTheHumanoids) {
  scenes::CharacterOptions c;
  c.yaw_deg = 70;
  c.position = Eigen::Vector3d(0.4, -0.3, 0.0);
  const Humanoid body(c);
  TrialResult r;
  std::vector<scenes::HumanoidPose> poses;
  for (const double t : {0.0, 0.01, 0.02, 0.04, 0.06, 0.07}) {  // 10 and 20 ms steps
    TickRecord tick;
    tick.t_s = t;
    poses.push_back(body.ForwardKinematics(Posture(body, static_cast<int>(r.timeline.size()))));
    tick.X_WL = poses.back().X_WL;
    r.timeline.push_back(tick);
  }
  const testing::Bvh bvh = testing::ParseBvh(MotionBvh(r, body, 0.01));
  ASSERT_EQ(bvh.frames, 8);
  ASSERT_EQ(bvh.motion.size(), 8u);
  const std::vector<int> frame_of_tick = {0, 1, 2, 4, 6, 7};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::vector<double>& values = bvh.motion[frame_of_tick[i]];
    const std::vector<Eigen::Isometry3d> X = testing::JointPoses(bvh, values);
    for (int l = 0; l < scenes::kNumLinks; ++l) {
      EXPECT_LT((World(X[l].translation()) - poses[i].X_WL[l].translation()).norm(), 1e-5)
          << "tick " << i << " " << scenes::LinkName(scenes::Link(l));
    }
    const auto ends = testing::EndSites(bvh, values);
    EXPECT_LT((World(ends.at("r_hand")) - body.PalmPosition_W(poses[i], scenes::Side::kRight)).norm(), 1e-5) << i;
    EXPECT_LT((World(ends.at("l_hand")) - body.PalmPosition_W(poses[i], scenes::Side::kLeft)).norm(), 1e-5) << i;
    EXPECT_LT((World(ends.at("head")) - body.HeadCentre_W(poses[i])).norm(), 1e-5) << i;
  }
  // Angles are unwrapped: no jump of 180 degrees or more between frames (atan2 alone would wrap at 180).
  for (std::size_t k = 1; k < bvh.motion.size(); ++k) {
    for (std::size_t v = 3; v < bvh.motion[k].size(); ++v) EXPECT_LT(std::abs(bvh.motion[k][v] - bvh.motion[k - 1][v]), 180.0);
  }
}

TEST(MotionBvh, NoTicksNoFrames) {
  const Humanoid body{scenes::CharacterOptions{}};
  const testing::Bvh bvh = testing::ParseBvh(MotionBvh(TrialResult{}, body, 0.02));
  EXPECT_EQ(bvh.frames, 0);
  EXPECT_TRUE(bvh.motion.empty());
  EXPECT_EQ(bvh.joints.size(), static_cast<std::size_t>(scenes::kNumLinks));
}

}  // namespace
}  // namespace eyecatch::sim
