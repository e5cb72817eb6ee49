#include <gtest/gtest.h>

#include "motor/interception.h"

namespace eyecatch::motor {
namespace {

BallEstimate Certain(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t, double var = 1e-6) {
  BallEstimate e;
  e.t_s = t;
  e.x << p, v;
  e.P = Matrix6d::Identity() * var;
  return e;
}

TEST(Interception, StraightPathPiercesTheSphereWhereTheGeometrySays) {
  BallisticParams still;
  still.g_W.setZero();
  // From 3 m straight at the head at 5 m/s: enters the 0.6 m sphere after 2.4 m, 0.48 s.
  const auto hit = FindInterception(Certain({3, 0, 1.6}, {-5, 0, 0}, 1.0), {0, 0, 1.6}, 0.6, 1.5, still);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t_s, 1.48, 1e-3);
  EXPECT_NEAR((hit->p_W - Eigen::Vector3d(0.6, 0, 1.6)).norm(), 0.0, 5e-3);
  EXPECT_NEAR((hit->v_W - Eigen::Vector3d(-5, 0, 0)).norm(), 0.0, 1e-12);
  // Its uncertainty is the predicted position covariance there: P + dt^2 P_v on each axis.
  EXPECT_NEAR(hit->sigma_m, std::sqrt(3 * 1e-6 * (1 + (hit->t_s - 1.0) * (hit->t_s - 1.0))), 1e-9);
  // A path passing 1 m to the side never pierces it; its closest point is straight across.
  EXPECT_FALSE(FindInterception(Certain({3, 1, 1.6}, {-5, 0, 0}, 0.0), {0, 0, 1.6}, 0.6, 1.5, still));
  const Interception near = ClosestApproach(Certain({3, 1, 1.6}, {-5, 0, 0}, 0.0), {0, 0, 1.6}, 1.5, still);
  EXPECT_NEAR(near.t_s, 0.6, 0.005);
  EXPECT_NEAR((near.p_W - Eigen::Vector3d(0, 1, 1.6)).norm(), 0.0, 0.03);
}

TEST(Interception, TheWorkspaceTakesWideThrowsAtTheirClosestPointAndUncertainOnesAtTheReachsEdge) {
  BallisticParams still;
  still.g_W.setZero();
  const Eigen::Vector3d shoulder(0, 0, 1.4);
  // Through the preferred sphere: its first entry, as FindInterception.
  const auto in = FindReachableInterception(Certain({3, 0, 1.4}, {-5, 0, 0}, 0.0), shoulder, 0.6, 0.72, 1.5, still);
  ASSERT_TRUE(in);
  EXPECT_NEAR((in->p_W - Eigen::Vector3d(0.6, 0, 1.4)).norm(), 0.0, 5e-3);
  // Passing 0.68 m off: outside the sphere, inside the reach: straight across from the shoulder.
  const auto wide = FindReachableInterception(Certain({3, 0.68, 1.4}, {-5, 0, 0}, 0.0), shoulder, 0.6, 0.72, 1.5, still);
  ASSERT_TRUE(wide);
  EXPECT_NEAR((wide->p_W - Eigen::Vector3d(0, 0.68, 1.4)).norm(), 0.0, 0.03);
  // 0.8 m off: out of reach when certain; within twice its 0.1 m sigma, taken at the reach's edge.
  EXPECT_FALSE(FindReachableInterception(Certain({3, 0.8, 1.4}, {-5, 0, 0}, 0.0), shoulder, 0.6, 0.72, 1.5, still));
  const auto unsure = FindReachableInterception(Certain({3, 0.8, 1.4}, {-5, 0, 0}, 0.0, 0.0025), shoulder, 0.6, 0.72,
                                                1.5, still);
  ASSERT_TRUE(unsure);
  EXPECT_NEAR((unsure->p_W - shoulder).norm(), 0.72, 1e-9);
  // Moving away: nothing ahead to take.
  EXPECT_FALSE(FindReachableInterception(Certain({0, 0.68, 1.4}, {5, 0, 0}, 0.0), shoulder, 0.6, 0.72, 1.5, still));
}

TEST(Interception, BallisticPathUsesTheInternalModel) {
  BallisticParams g;  // gravity
  const BallEstimate e = Certain({4, 0, 1.0}, {-4, 0, 5}, 0.0);
  const auto hit = FindInterception(e, {0, 0, 1.6}, 0.6, 2.0, g);
  ASSERT_TRUE(hit);
  const double t = hit->t_s;
  const Eigen::Vector3d p(4 - 4 * t, 0, 1.0 + 5 * t - 0.5 * 9.81 * t * t);
  EXPECT_NEAR((hit->p_W - p).norm(), 0.0, 1e-9);
  EXPECT_NEAR((p - Eigen::Vector3d(0, 0, 1.6)).norm(), 0.6, 0.01);
  EXPECT_LT(hit->v_W.z(), 0.0);  // on the way down
}

}  // namespace
}  // namespace eyecatch::motor
