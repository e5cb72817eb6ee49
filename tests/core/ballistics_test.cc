#include <gtest/gtest.h>

#include "core/ball_estimate.h"
#include "core/ballistics.h"
#include "core/eye_coordinates.h"

namespace eyecatch {
namespace {

TEST(Ballistics, ClosedFormWithoutDrag) {
  BallisticParams params;
  Eigen::Vector3d p(5, 0.2, 1.4), v(-3.8, -0.15, 5.6);
  PropagateBallistic(params, 1.2, p, v);
  EXPECT_NEAR(p.x(), 5 - 3.8 * 1.2, 1e-12);
  EXPECT_NEAR(p.z(), 1.4 + 5.6 * 1.2 - 0.5 * 9.81 * 1.44, 1e-12);
  EXPECT_NEAR(v.z(), 5.6 - 9.81 * 1.2, 1e-12);
}

TEST(Ballistics, DragIntegratesAccuratelyAndSlowsTheBall) {
  BallisticParams params;
  params.drag_k = 0.02;
  // Vertical fall with drag has a closed form: v(t) = -vt tanh(g t / vt), vt = sqrt(g / k).
  Eigen::Vector3d p(0, 0, 10), v(0, 0, 0);
  PropagateBallistic(params, 1.0, p, v);
  const double vt = std::sqrt(9.81 / 0.02);
  EXPECT_NEAR(v.z(), -vt * std::tanh(9.81 / vt), 1e-8);
  EXPECT_NEAR(p.z(), 10 - vt * vt / 9.81 * std::log(std::cosh(9.81 / vt)), 1e-8);
}

TEST(EyeCoordinates, RoundTrip) {
  const Eigen::Vector3d p(2.0, -0.5, 0.7);
  const Eigen::Vector3d z = EyeSphericalFromPoint<double>(p);
  EXPECT_NEAR(z[2], p.norm(), 1e-15);
  EXPECT_NEAR((PointFromEyeSpherical<double>(z) - p).norm(), 0.0, 1e-14);
}

TEST(BallEstimate, PredictionMovesMeanAndGrowsCovariance) {
  BallEstimate e;
  e.t_s = 1.0;
  e.x << 0, 0, 2, 1, 0, 0;
  e.P = Matrix6d::Identity() * 0.01;
  const BallEstimate p = PredictEstimate(e, 1.5, BallisticParams{});
  EXPECT_NEAR(p.x[0], 0.5, 1e-12);
  EXPECT_NEAR(p.x[2], 2 - 0.5 * 9.81 * 0.25, 1e-12);
  // Position variance: 0.01 + 0.25 * 0.01 on each axis.
  EXPECT_NEAR(p.P(0, 0), 0.0125, 1e-12);
  EXPECT_NEAR(p.PositionSigma(), std::sqrt(3 * 0.0125), 1e-12);
}

}  // namespace
}  // namespace eyecatch
