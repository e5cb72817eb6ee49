#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "motor/rotation_submovement.h"

namespace eyecatch::motor {
namespace {

Eigen::Matrix3d Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

double Angle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return Eigen::AngleAxisd(A * B.transpose()).angle(); }

TEST(RotationSubmovementSequence, SuperpositionReachesTheLastDestinationExactly) {
  const Eigen::Matrix3d R0 = Rot(0.3, {0, 0, 1});
  RotationSubmovementSequence s(R0);
  const Eigen::Matrix3d R1 = Rot(0.8, {1, 2, 0}) * R0;
  const Eigen::Matrix3d R2 = Rot(-0.6, {0, 1, 1}) * R1;
  s.MoveTo(0.0, 0.4, R1);
  // A correction while the first is under way: the rotation from the previous destination (Eq. 3).
  const RotationSubmovement& second = s.MoveTo(0.2, 0.4, R2, Profile::kLatePeak);
  EXPECT_NEAR((Rot(second.w_W.norm(), second.w_W) - R2 * R1.transpose()).norm(), 0.0, 1e-12);
  EXPECT_LT(Angle(s.Orientation(0.61), R2), 1e-12);
  EXPECT_LT(Angle(s.Orientation(0.0), R0), 1e-15);
  EXPECT_TRUE(s.Moving(0.5));
  EXPECT_FALSE(s.Moving(0.7));
}

TEST(RotationSubmovementSequence, OneSubmovementTurnsAlongTheGeodesicWithTheBell) {
  RotationSubmovementSequence s;
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -1, 2).normalized();
  s.MoveTo(1.0, 0.5, Rot(1.2, axis));
  for (double t : {1.1, 1.25, 1.4}) {
    const Eigen::AngleAxisd aa(s.Orientation(t));
    EXPECT_NEAR(aa.angle(), 1.2 * MinJerkPosition(1.0, 1.5, t), 1e-12);
    EXPECT_NEAR((aa.axis() - axis).norm(), 0.0, 1e-9);
  }
  EXPECT_NEAR(s.AngularVelocity_W(1.25).norm(), 1.875 * 1.2 / 0.5, 1e-12);  // Eq. (2)'s peak
}

TEST(RotationSubmovementSequence, AngularVelocityIsTheDerivative) {
  RotationSubmovementSequence s(Rot(0.2, {1, 0, 0}));
  s.MoveTo(0.0, 0.4, Rot(0.9, {0, 1, 0.3}) * s.destination());
  s.MoveTo(0.15, 0.3, Rot(0.7, {1, 0, 1}) * s.destination(), Profile::kLatePeak);
  for (double t : {0.1, 0.2, 0.33}) {
    const double h = 1e-6;
    // dR/dt R^T = [omega]x.
    const Eigen::Matrix3d W = (s.Orientation(t + h) - s.Orientation(t - h)) / (2 * h) * s.Orientation(t).transpose();
    const Eigen::Vector3d omega(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_NEAR((omega - s.AngularVelocity_W(t)).norm(), 0.0, 1e-6) << t;
  }
}

TEST(MinimalRotation, CarriesOneDirectionOntoAnotherAboutTheirNormal) {
  const Eigen::Vector3d a(1, 0, 0), b = Eigen::Vector3d(0.3, 0.4, 0.8).normalized();
  const Eigen::Matrix3d R = MinimalRotation(a, b);
  EXPECT_NEAR((R * a - b).norm(), 0.0, 1e-12);
  EXPECT_NEAR((R * a.cross(b).normalized() - a.cross(b).normalized()).norm(), 0.0, 1e-12);  // axis fixed
  EXPECT_NEAR((MinimalRotation(a, a) - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((MinimalRotation(a, -a) * a + a).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace eyecatch::motor
