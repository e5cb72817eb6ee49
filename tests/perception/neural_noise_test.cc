// The report's "neural" noise model: its covariance in closed form, its draws keyed by frame (the same
// whichever thread draws), their statistics.

#include "perception/neural_noise.h"

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "core/eye_coordinates.h"
#include "core/units.h"

namespace eyecatch::perception {
namespace {

NeuralNoiseOptions Options() {
  NeuralNoiseOptions o;
  o.acuity_rad = kArcminToRad;  // 20/20
  o.e2_rad = DegToRad(2.5);
  o.depth_weber = 0.05;
  o.seed = 5;
  return o;
}

TEST(NeuralNoise, CovarianceFollowsAcuityAndWeber) {
  const NeuralNoise noise(Options());
  // On the visual axis: the MAR; at E2: twice it; depth: 5% of the range, whatever the direction.
  const Eigen::Matrix3d R0 = noise.Covariance(Eigen::Vector3d(0, 0, 4.0));
  EXPECT_NEAR(std::sqrt(R0(1, 1)), kArcminToRad, 1e-15);
  EXPECT_NEAR(std::sqrt(R0(0, 0)), kArcminToRad, 1e-15);
  EXPECT_NEAR(std::sqrt(R0(2, 2)), 0.2, 1e-12);
  const Eigen::Matrix3d R1 = noise.Covariance(Eigen::Vector3d(0, DegToRad(2.5), 2.0));
  EXPECT_NEAR(std::sqrt(R1(1, 1)), 2 * kArcminToRad, 1e-12);
  EXPECT_NEAR(std::sqrt(R1(0, 0)) * std::cos(DegToRad(2.5)), 2 * kArcminToRad, 1e-12);  // azimuth spreads by 1/cos el
  EXPECT_NEAR(std::sqrt(R1(2, 2)), 0.1, 1e-12);
}

TEST(NeuralNoise, DrawsAreKeyedByFrameNotByThread) {
  const NeuralNoise noise(Options());
  BallMeasurement m;
  m.z = Eigen::Vector3d(0.1, -0.05, 3.0);
  const BallMeasurement a = noise.Apply(m, 17);
  BallMeasurement b;
  std::thread([&] { b = noise.Apply(m, 17); }).join();
  EXPECT_EQ(a.z, b.z);
  EXPECT_NE(a.z, noise.Apply(m, 18).z);
  EXPECT_TRUE(a.R.isApprox(m.R + noise.Covariance(m.z), 1e-15));
}

TEST(NeuralNoise, DrawsHaveTheModelsCovariance) {
  const NeuralNoise noise(Options());
  BallMeasurement m;
  m.z = Eigen::Vector3d(0.2, 0.1, 3.0);
  const Eigen::Matrix3d R = noise.Covariance(m.z);
  const int n = 20000;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = noise.Apply(m, i).z - m.z;
    mean += d / n;
    cov += d * d.transpose() / n;
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mean[k] / std::sqrt(R(k, k)), 0.0, 0.05) << k;
    EXPECT_NEAR(cov(k, k) / R(k, k), 1.0, 0.05) << k;
  }
  EXPECT_NEAR(cov(0, 2) / std::sqrt(R(0, 0) * R(2, 2)), 0.0, 0.05);
}

}  // namespace
}  // namespace eyecatch::perception
