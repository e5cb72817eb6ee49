// The outcome judge on synthetic paths with known answers.

#include <gtest/gtest.h>

#include "core/units.h"
#include "sim/trial_outcome.h"

namespace eyecatch::sim {
namespace {

// A ball flying along -x at 5 m/s through (0, offset) at t = 1 s, a palm resting at the origin with its
// normal along `normal`, sampled every millisecond from 0.8 to 1.2 s.
ContactJudge RunJudge(const ContactOptions& o, const Eigen::Vector3d& offset, const Eigen::Vector3d& normal,
                 double grasp_closed_s, double until = 1.2) {
  ContactJudge judge(o);
  for (int k = 0; k <= 400 && 0.8 + 0.001 * k <= until + 1e-12; ++k) {
    ContactSample s;
    s.t_s = 0.8 + 0.001 * k;
    s.palm_W = Eigen::Vector3d::Zero();
    s.palm_normal_W = normal.normalized();
    s.ball_v_W = Eigen::Vector3d(-5, 0, 0);
    s.ball_W = offset + s.ball_v_W * (s.t_s - 1.0);
    s.shoulder_W = Eigen::Vector3d(-0.4, 0, 0);
    s.grasp_closed_s = grasp_closed_s;
    if (judge.Observe(s)) break;
  }
  judge.Finish();
  return judge;
}

TEST(ContactJudge, BallIntoAFacingClosingPalmIsCaught) {
  const ContactOptions o;
  const ContactJudge j = RunJudge(o, Eigen::Vector3d::Zero(), {1, 0, 0}, 1.02);
  EXPECT_EQ(j.outcome(), Outcome::kCaught);
  EXPECT_EQ(ToString(j.reason()), "");
  // In the hand at 7 cm from the palm centre, 14 ms before it passes the centre.
  EXPECT_NEAR(j.contact_time_s(), 1.0 - o.capture_radius_m / 5, 0.0011);
  EXPECT_LT(j.contact_distance_m(), o.capture_radius_m);
  EXPECT_NEAR(j.contact_attack_error_rad(), 0.0, 1e-12);  // a 90 degree angle of attack
  EXPECT_NEAR((j.held_offset_W() - Eigen::Vector3d(j.contact_distance_m(), 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(ToString(j.outcome()), "caught");
}

TEST(ContactJudge, PalmTurnedAwayDropsTheBall) {
  const ContactJudge j = RunJudge(ContactOptions{}, Eigen::Vector3d::Zero(), {0, 0, 1}, 1.02);  // 90 degrees off
  EXPECT_EQ(j.outcome(), Outcome::kDropped);
  EXPECT_EQ(ToString(j.reason()), "palm_turned_away");
  EXPECT_NEAR(RadToDeg(j.contact_attack_error_rad()), 90.0, 1e-9);
  EXPECT_EQ(ToString(j.outcome()), "touched_but_dropped");
}

TEST(ContactJudge, GraspTimingDecidesLateAndEarly) {
  const ContactOptions o;
  // The grasp would begin closing only at 1.2 s: the ball came first, the hand was late.
  EXPECT_EQ(ToString(RunJudge(o, Eigen::Vector3d::Zero(), {1, 0, 0}, 1.2 + o.grasp_duration_s).reason()), "late");
  // It had shut at 0.9 s: too early.
  EXPECT_EQ(ToString(RunJudge(o, Eigen::Vector3d::Zero(), {1, 0, 0}, 0.9).reason()), "early");
  // No decision, no grasp: late.
  const ContactJudge never = RunJudge(o, Eigen::Vector3d::Zero(), {1, 0, 0}, INFINITY);
  EXPECT_EQ(never.outcome(), Outcome::kDropped);
  EXPECT_EQ(ToString(never.reason()), "late");
}

TEST(ContactJudge, AGlancingTouchIsDroppedInTheWrongPlace) {
  const ContactOptions o;
  const ContactJudge j = RunJudge(o, Eigen::Vector3d(0, 0.09, 0), {1, 0, 0}, 1.02);  // between capture and touch radius
  EXPECT_EQ(j.outcome(), Outcome::kDropped);
  EXPECT_EQ(ToString(j.reason()), "wrong_place");
  EXPECT_NEAR(j.contact_time_s(), 1.0, 0.0011);  // the closest moment of the touch
  EXPECT_NEAR(j.contact_distance_m(), 0.09, 1e-3);
}

TEST(ContactJudge, MissesSayWhy) {
  const ContactOptions o;
  // 30 cm away: the palm was never where the ball went; within the arm's reach of the shoulder.
  const ContactJudge wrong = RunJudge(o, Eigen::Vector3d(0, 0.3, 0), {1, 0, 0}, 1.02);
  EXPECT_EQ(wrong.outcome(), Outcome::kMissed);
  EXPECT_EQ(ToString(wrong.reason()), "wrong_place");
  EXPECT_TRUE(std::isnan(wrong.contact_time_s()));
  EXPECT_NEAR(wrong.closest_m(), 0.3, 1e-9);
  // 1.5 m away from the shoulder: out of reach.
  EXPECT_EQ(ToString(RunJudge(o, Eigen::Vector3d(0, 1.5, 0), {1, 0, 0}, 1.02).reason()), "out_of_reach");

  // The palm arrives at the ball's path only after the ball has gone by: late.
  ContactJudge late(o);
  for (int k = 0; k <= 400; ++k) {
    ContactSample s;
    s.t_s = 0.8 + 0.001 * k;
    s.ball_v_W = Eigen::Vector3d(-5, 0, 0);
    s.ball_W = Eigen::Vector3d(0, 0.3, 0) + s.ball_v_W * (s.t_s - 1.0);
    s.palm_W = Eigen::Vector3d(0, std::max(0.0, 0.3 * (s.t_s - 1.0) / 0.1), 0);  // 0 -> 0.3 m from 1.0 to 1.1 s
    s.palm_W.y() = std::min(s.palm_W.y(), 0.3);
    s.shoulder_W = Eigen::Vector3d(-0.4, 0, 0);
    late.Observe(s);
  }
  late.Finish();
  EXPECT_EQ(late.outcome(), Outcome::kMissed);
  EXPECT_EQ(ToString(late.reason()), "late");
}

}  // namespace
}  // namespace eyecatch::sim
