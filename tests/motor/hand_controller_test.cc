#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/units.h"
#include "motor/hand_controller.h"
#include "motor/interception.h"

namespace eyecatch::motor {
namespace {

BallEstimate Estimate(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t, double var) {
  BallEstimate e;
  e.t_s = t;
  e.x << p, v;
  e.P = Matrix6d::Identity() * var;
  return e;
}

struct Scenario {
  Eigen::Vector3d shoulder{0, -0.19, 1.41};
  Eigen::Isometry3d X_WE = Eigen::Isometry3d(Eigen::Translation3d(0.08, 0, 1.6));
  std::optional<BallEstimate> estimate;
  BallisticParams model;

  HandContext At(double t) {
    HandContext c;
    c.t_s = t;
    c.estimate = &estimate;
    c.X_WE = X_WE;
    c.gaze_destination_W = X_WE.linear().col(0);  // no saccade: the gaze stays where it is
    c.shoulder_W = shoulder;
    c.model = model;
    return c;
  }
};

TEST(HandController, ReactiveSubmovementsGoToTheReadyPoseOfEquationSix) {
  const HandOptions o;
  const HandController c{o};
  const Eigen::Vector3d palm0(0.3, -0.25, 1.1);
  HandState s = c.Initial(palm0, Eigen::Matrix3d::Identity());
  Scenario sc;
  sc.estimate = Estimate({5, 0, 1.4}, {-4, 0, 5}, 0.1, 1.0);  // rising, uncertain: no decision
  c.OnProgram(s, sc.At(0.1));
  c.Step(s, sc.At(0.1));
  EXPECT_EQ(s.phase, HandPhase::kReactive);
  EXPECT_TRUE(std::isnan(s.decision_s));
  const Eigen::Vector3d p_ready_E(o.ready_distance_m * std::cos(o.ready_depression_rad), o.ready_lateral_m,
                                  -o.ready_distance_m * std::sin(o.ready_depression_rad));
  const Eigen::Vector3d ready1 = sc.X_WE * p_ready_E;
  ASSERT_EQ(s.log.size(), 1u);
  EXPECT_NEAR((s.log[0].b_W - (ready1 - palm0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.log[0].end_s - s.log[0].onset_s, o.duration_s, 1e-12);
  // The next program, mid-way: b = new ready pose - previous destination, not - current position.
  sc.X_WE.linear() = RotationFromAzEl(0.1, 0.3);
  c.OnProgram(s, sc.At(0.3));
  const Eigen::Vector3d ready2 = sc.X_WE * p_ready_E;
  EXPECT_NEAR((s.log[1].b_W - (ready2 - ready1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.Target(s, 1.0) - ready2).norm(), 0.0, 1e-12);
  // The palm turns toward the ready orientation: facing the gaze, tilted up, on the late bell.
  const double e = o.ready_palm_elevation_rad;
  const Eigen::Vector3d n_ready = sc.X_WE.linear() * Eigen::Vector3d(std::cos(e), 0, std::sin(e));
  EXPECT_NEAR((c.PalmNormal(s, 1.0) - n_ready).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.R_WH.submovements().back().profile, Profile::kLatePeak);
  EXPECT_EQ(c.Grasp(s, 1.0), 0.0);  // the hand stays open
}

TEST(HandController, DecisionSendsTheFinalSubmovementToArriveWithTheBall) {
  const HandOptions o;
  const HandController c{o};
  HandState s = c.Initial({0.3, -0.25, 1.1}, Eigen::Matrix3d::Identity());
  Scenario sc;
  sc.model.g_W.setZero();
  // Straight at the head at 5 m/s, certain: the path pierces the 0.6 m sphere around the shoulder at
  // x = sqrt(0.6^2 - 0.19^2 - 0.19^2), (3 - x) / 5 s on.
  sc.estimate = Estimate({3, 0, 1.6}, {-5, 0, 0}, 0.0, 1e-6);
  const double x_hit = std::sqrt(0.36 - 2 * 0.19 * 0.19), t_hit = (3 - x_hit) / 5;
  c.OnProgram(s, sc.At(0.0));
  c.Step(s, sc.At(0.0));
  ASSERT_EQ(s.phase, HandPhase::kProactive);
  EXPECT_EQ(s.decision_s, 0.0);
  EXPECT_LT(s.decision_variable_m, o.decision_sigma_m);
  ASSERT_TRUE(s.log.back().final);
  EXPECT_NEAR(s.log.back().end_s, t_hit, 1e-3);
  EXPECT_NEAR((s.target.destination() - Eigen::Vector3d(x_hit, 0, 1.6)).norm(), 0.0, 5e-3);
  // Palm against the ball's velocity (90 degree angle of attack), reached on arrival.
  EXPECT_NEAR((c.PalmNormal(s, s.log.back().end_s) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-9);
  // The grasp closes in the last submovement, shut on arrival.
  EXPECT_NEAR(s.grasp_closed_s, s.log.back().end_s, 1e-12);
  EXPECT_EQ(c.Grasp(s, s.grasp_closed_s - o.grasp_duration_s), 0.0);
  EXPECT_GT(c.Grasp(s, s.grasp_closed_s - o.grasp_duration_s / 2), 0.4);
  EXPECT_EQ(c.Grasp(s, s.grasp_closed_s), 1.0);
  // A later program corrects toward the new interception point, still arriving at the predicted time.
  sc.estimate = Estimate({2.0, 0.05, 1.6}, {-5, 0, 0}, 0.2, 1e-6);
  const Eigen::Vector3d before = s.target.destination();
  c.OnProgram(s, sc.At(0.2));
  const auto hit = FindInterception(*sc.estimate, sc.shoulder, o.catch_distance_m, o.horizon_s, sc.model);
  ASSERT_TRUE(hit);
  EXPECT_NEAR((s.log.back().b_W - (hit->p_W - before)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.log.back().end_s, hit->t_s, 1e-12);
}

TEST(HandController, NoDecisionWhileTheInterceptionPointIsUncertain) {
  const HandController c{HandOptions{}};
  HandState s = c.Initial({0.3, -0.25, 1.1}, Eigen::Matrix3d::Identity());
  Scenario sc;
  sc.model.g_W.setZero();
  // 17 cm at the start, more at the sphere; over a second away: time enough to wait.
  sc.estimate = Estimate({6, 0, 1.6}, {-5, 0, 0}, 0.0, 0.01);
  c.OnProgram(s, sc.At(0.0));
  c.Step(s, sc.At(0.0));
  EXPECT_EQ(s.phase, HandPhase::kReactive);
  EXPECT_GT(s.decision_variable_m, HandOptions{}.decision_sigma_m);
}

TEST(HandController, AnUncertainBallStillGetsTheDecisionAtTheLatestStart) {
  const HandOptions o;
  const HandController c{o};
  const Eigen::Vector3d palm0(0.3, -0.25, 1.1);
  Scenario sc;
  sc.model.g_W.setZero();
  const double x_hit = std::sqrt(0.36 - 2 * 0.19 * 0.19);
  // The latest start: the final movement (minimum jerk at max_speed_mps) plus one correction cycle
  // before the arrival. Before it the hand waits; at it, it goes.
  const double needed = std::max(o.min_final_duration_s,
                                 1.875 * (Eigen::Vector3d(x_hit, 0, 1.6) - palm0).norm() / o.max_speed_mps) + o.correction_s;
  for (const double margin : {0.05, -0.05}) {
    HandState s = c.Initial(palm0, Eigen::Matrix3d::Identity());
    const double x0 = x_hit + 5 * (needed + margin);
    sc.estimate = Estimate({x0, 0, 1.6}, {-5, 0, 0}, 0.0, 0.01);
    c.OnProgram(s, sc.At(0.0));  // the first program: reactive
    c.Step(s, sc.At(0.0));
    EXPECT_GT(s.decision_variable_m, o.decision_sigma_m);
    EXPECT_EQ(s.phase, margin > 0 ? HandPhase::kReactive : HandPhase::kProactive) << margin;
  }
}

TEST(HandController, AThrowWideOfThePreferredSphereButWithinReachGetsADecision) {
  const HandOptions o;
  const HandController c{o};
  HandState s = c.Initial({0.3, -0.25, 1.1}, Eigen::Matrix3d::Identity());
  Scenario sc;
  sc.model.g_W.setZero();
  // Passing 0.68 m to the shoulder's right: outside the 0.6 m sphere, inside the 0.72 m reach.
  sc.estimate = Estimate({3, -0.87, 1.41}, {-5, 0, 0}, 0.0, 1e-6);
  c.OnProgram(s, sc.At(0.0));
  c.Step(s, sc.At(0.0));
  ASSERT_EQ(s.phase, HandPhase::kProactive);
  EXPECT_NEAR((s.target.destination() - Eigen::Vector3d(0, -0.87, 1.41)).norm(), 0.0, 0.03);
  EXPECT_NEAR(*s.intercept_t_s, 0.6, 0.006);
}

TEST(HandController, PastTheApexAMissedSphereSendsTheHandToThePathAtTwoMetresPerSecond) {
  const HandOptions o;
  const HandController c{o};
  const Eigen::Vector3d palm0(0.3, -0.25, 1.1);
  HandState s = c.Initial(palm0, Eigen::Matrix3d::Identity());
  Scenario sc;
  // Falling, passing 1.2 m to the right of the head: no interception, ever.
  sc.estimate = Estimate({2.5, -1.2, 1.8}, {-5, 0, -1}, 0.0, 1e-6);
  c.OnProgram(s, sc.At(0.0));
  ASSERT_EQ(s.log.size(), 1u);
  EXPECT_FALSE(s.log[0].final);
  const Eigen::Vector3d goal = s.target.destination();
  EXPECT_LE((goal - Eigen::Vector3d(0, -0.19, 1.41)).norm(), o.reach_m + 1e-9);  // within reach
  const double T = s.log[0].end_s - s.log[0].onset_s;
  EXPECT_LE(1.875 * (goal - palm0).norm() / T, o.max_speed_mps + 1e-9);  // minimum-jerk peak speed
  double peak = 0;
  for (double t = 0; t <= T; t += 0.001) peak = std::max(peak, s.target.Velocity(t).norm());
  EXPECT_LE(peak, o.max_speed_mps + 1e-6);
}

}  // namespace
}  // namespace eyecatch::motor
