#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/units.h"
#include "motor/gaze_controller.h"

namespace eyecatch::motor {
namespace {

BallEstimate Certain(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t) {
  BallEstimate e;
  e.t_s = t;
  e.x << p, v;
  e.P = Matrix6d::Identity() * 1e-6;
  return e;
}

TEST(GazeController, NoSaccadeUntilTheEstimateIsCertain) {
  const GazeController c{GazeOptions{}};
  GazeState s = c.Initial({0, 0});
  BallEstimate e = Certain({3, 1, 0}, {0, 0, 0}, 0.0);
  e.P = Matrix6d::Identity();  // sigma = sqrt(3) m
  EXPECT_FALSE(c.Step(s, 0.0, e, Eigen::Vector3d::Zero(), BallisticParams{}));
  EXPECT_FALSE(c.Step(s, 0.0, std::nullopt, Eigen::Vector3d::Zero(), BallisticParams{}));
}

TEST(GazeController, AnUncertainEstimateIsLookedAtAfterASaccadesLatency) {
  GazeOptions o;
  o.max_wait_s = 0.25;
  const GazeController c{o};
  GazeState s = c.Initial({0, 0});
  BallEstimate e = Certain({3, 1, 0}, {0, 0, 0}, 0.0);
  e.P = Matrix6d::Identity();  // sigma = sqrt(3) m, far above the threshold throughout
  // Nothing before the estimate, nor until max_wait_s after the first one (here at 0.05 s) ...
  EXPECT_FALSE(c.Step(s, 0.0, std::nullopt, Eigen::Vector3d::Zero(), BallisticParams{}));
  for (double t = 0.05; t < 0.299; t += 0.01) {
    e.t_s = t;
    EXPECT_FALSE(c.Step(s, t, e, Eigen::Vector3d::Zero(), BallisticParams{})) << t;
  }
  // ... then the saccade to where the estimate says.
  e.t_s = 0.3;
  const auto program = c.Step(s, 0.3, e, Eigen::Vector3d::Zero(), BallisticParams{});
  ASSERT_TRUE(program && program->saccade);
  EXPECT_NEAR(program->saccade->onset_s, 0.3, 1e-12);
  EXPECT_NEAR(RadToDeg(program->saccade->amplitude_rad), RadToDeg(std::atan2(1.0, 3.0)), 0.5);
}

TEST(GazeController, SaccadeFollowsTheMainSequenceAndLandsOnTheTarget) {
  GazeOptions o;
  o.pursuit = false;
  const GazeController c{o};
  GazeState s = c.Initial({0, 0});
  BallisticParams still;
  still.g_W.setZero();
  const Eigen::Vector3d target = 3.0 * DirectionFromAzEl(DegToRad(10), 0);
  const auto program = c.Step(s, 0.1, Certain(target, {0, 0, 0}, 0.1), Eigen::Vector3d::Zero(), still);
  ASSERT_TRUE(program && program->saccade);
  EXPECT_NEAR(RadToDeg(program->saccade->amplitude_rad), 10.0, 1e-9);
  EXPECT_NEAR(program->saccade->end_s - program->saccade->onset_s, 0.0022 * 10 + 0.021, 1e-9);
  EXPECT_NEAR(RadToDeg(c.Gaze(s, 1.0).x()), 10.0, 1e-9);
  // The next program waits for the visuomotor cycle.
  EXPECT_FALSE(c.Step(s, 0.2, Certain(3.0 * DirectionFromAzEl(0.5, 0), {0, 0, 0}, 0.2), Eigen::Vector3d::Zero(), still));
}

TEST(GazeController, PursuitIsVelocityLimitedWithGainBelowOne) {
  GazeOptions o;
  o.saccades = false;
  const GazeController c{o};
  GazeState s = c.Initial({0, 0});
  BallisticParams still;
  still.g_W.setZero();
  // A target crossing at 4 m/s at 1 m: over 140 deg/s, faster than pursuit can go.
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.02 * k;
    c.Step(s, t, Certain({1, 4 * t, 0}, {0, 4, 0}, t), Eigen::Vector3d::Zero(), still);
  }
  EXPECT_NEAR(RadToDeg(s.pursuit_velocity.norm()), o.pursuit_max_speed_rad_s * kRadToDeg, 1e-6);
  // A slow target: the gaze velocity is the gain times the target's.
  GazeState slow = c.Initial({0, 0});
  for (int k = 0; k <= 5; ++k) {
    const double t = 0.02 * k;
    c.Step(slow, t, Certain({2, 0.2 * t, 0}, {0, 0.2, 0}, t), Eigen::Vector3d::Zero(), still);
  }
  EXPECT_NEAR(slow.pursuit_velocity.x(), o.pursuit_gain * 0.1, 1e-3);
}

TEST(GazeController, ReportPursuitLawRemovesTheErrorInOneUpdate) {
  // v = (p^(t + Dt) - g(t)) / Dt: k_v = k_p = 1.
  GazeOptions o;
  o.saccades = false;
  o.pursuit_gain = 1.0;
  o.pursuit_position_gain = 1.0;
  const GazeController c{o};
  GazeState s = c.Initial({0, 0});
  BallisticParams still;
  still.g_W.setZero();
  const Eigen::Vector3d target = 3.0 * DirectionFromAzEl(DegToRad(1.0), 0);
  ASSERT_TRUE(c.Step(s, 0.0, Certain(target, {0, 0, 0}, 0.0), Eigen::Vector3d::Zero(), still));  // pursuit starts
  c.Step(s, 0.02, Certain(target, {0, 0, 0}, 0.02), Eigen::Vector3d::Zero(), still);
  EXPECT_NEAR(RadToDeg(s.pursuit_velocity.x()), 1.0 / 0.02, 1e-9);  // 50 deg/s, under the limit
  EXPECT_NEAR(RadToDeg(c.Gaze(s, 0.04).x()), 1.0, 1e-9);
  // The default is velocity matching: no position term, the error is left to the saccades.
  GazeOptions matching;
  matching.saccades = false;
  const GazeController m{matching};
  GazeState ms = m.Initial({0, 0});
  m.Step(ms, 0.0, Certain(target, {0, 0, 0}, 0.0), Eigen::Vector3d::Zero(), still);
  m.Step(ms, 0.02, Certain(target, {0, 0, 0}, 0.02), Eigen::Vector3d::Zero(), still);
  EXPECT_NEAR(ms.pursuit_velocity.norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace eyecatch::motor
