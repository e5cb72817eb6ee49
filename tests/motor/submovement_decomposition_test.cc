#include <gtest/gtest.h>

#include "core/random.h"
#include "motor/min_jerk.h"
#include "motor/submovement_decomposition.h"

namespace eyecatch::motor {
namespace {

struct Truth {
  double onset, duration;
  Eigen::VectorXd b;
};

// A profile sampled every 10 ms (the simulator's rate), with Gaussian noise of `noise` times its peak.
void Synthesize(const std::vector<Truth>& truth, double noise, std::uint64_t seed, std::vector<double>* t,
                Eigen::MatrixXd* y) {
  const int n = 121;  // 0 .. 1.2 s
  const int D = static_cast<int>(truth[0].b.size());
  t->resize(n);
  *y = Eigen::MatrixXd::Zero(n, D);
  for (int k = 0; k < n; ++k) {
    (*t)[k] = 0.01 * k;
    for (const Truth& s : truth) y->row(k) += s.b.transpose() * MinJerkVelocity(s.onset, s.onset + s.duration, (*t)[k]);
  }
  const double peak = y->rowwise().norm().maxCoeff();
  RandomStream rng(seed, StreamPurpose::kTest, {});
  for (int k = 0; k < n; ++k) {
    for (int d = 0; d < D; ++d) (*y)(k, d) += noise * peak * rng.Normal();
  }
}

Eigen::VectorXd V(std::initializer_list<double> x) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(x.size()));
  int i = 0;
  for (double xi : x) v[i++] = xi;
  return v;
}

TEST(SubmovementDecomposition, RecoversThreeKnownSubmovementsFromANoisySpeedProfile) {
  // Three overlapping bells with 1% noise: onsets within 10 ms, amplitudes within 5%.
  const std::vector<Truth> truth = {{0.10, 0.40, V({0.30})}, {0.35, 0.30, V({0.15})}, {0.60, 0.45, V({0.25})}};
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::vector<double> t;
    Eigen::MatrixXd y;
    Synthesize(truth, 0.01, seed, &t, &y);
    DecompositionOptions o;
    o.submovements = 3;
    o.nonnegative = true;
    const Decomposition d = DecomposeSubmovements(t, y, o);
    ASSERT_EQ(d.submovements.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d.submovements[i].onset_s, truth[i].onset, 0.010) << "seed " << seed << " submovement " << i;
      EXPECT_NEAR(d.submovements[i].amplitude(), truth[i].b.norm(), 0.05 * truth[i].b.norm()) << "seed " << seed << " " << i;
      EXPECT_NEAR(d.submovements[i].duration_s, truth[i].duration, 0.03) << "seed " << seed << " " << i;
    }
    // The residual is the noise: 1% of the peak, give or take.
    const double peak = y.cwiseAbs().maxCoeff();
    EXPECT_LT(d.rms_residual, 0.015 * peak);
    EXPECT_GT(d.rms_residual, 0.005 * peak);
    EXPECT_LT(d.relative_residual, 1e-3);
  }
}

TEST(SubmovementDecomposition, RecoversVectorSubmovementsFromAVelocityProfile) {
  // Two submovements in different directions, overlapping: the speed alone would not add up.
  const std::vector<Truth> truth = {{0.15, 0.40, V({0.25, 0.10, 0.05})}, {0.40, 0.35, V({-0.05, 0.20, 0.10})}};
  std::vector<double> t;
  Eigen::MatrixXd y;
  Synthesize(truth, 0.01, 7, &t, &y);
  DecompositionOptions o;
  o.submovements = 2;
  const Decomposition d = DecomposeSubmovements(t, y, o);
  ASSERT_EQ(d.submovements.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(d.submovements[i].onset_s, truth[i].onset, 0.010) << i;
    EXPECT_LT((d.submovements[i].b - truth[i].b).norm(), 0.05 * truth[i].b.norm()) << i;
  }
  // The velocity composes what the parts say.
  const Eigen::MatrixXd sum = d.VelocityOne(0, t) + d.VelocityOne(1, t);
  EXPECT_NEAR((sum - d.Velocity(t)).norm(), 0.0, 1e-12);
}

TEST(SubmovementDecomposition, RecoversSubmovementsFromAPositionTrajectory) {
  // A reach and a correction, recorded as positions with 1 mm of noise (motion capture): fitted as
  // positions, with the starting point unknown.
  const std::vector<Truth> truth = {{0.10, 0.45, V({0.30, -0.10, 0.20})}, {0.40, 0.30, V({0.05, 0.08, -0.04})}};
  const Eigen::Vector3d start(0.4, -0.3, 1.1);
  std::vector<double> t(121);
  Eigen::MatrixXd x(121, 3);
  RandomStream rng(3, StreamPurpose::kTest, {});
  for (int k = 0; k < 121; ++k) {
    t[k] = 0.01 * k;
    x.row(k) = start.transpose();
    for (const Truth& s : truth) x.row(k) += s.b.transpose() * MinJerkPosition(s.onset, s.onset + s.duration, t[k]);
    for (int d = 0; d < 3; ++d) x(k, d) += 0.001 * rng.Normal();
  }
  DecompositionOptions o;
  o.submovements = 2;
  o.position = true;
  const Decomposition d = DecomposeSubmovements(t, x, o);
  ASSERT_EQ(d.submovements.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(d.submovements[i].onset_s, truth[i].onset, 0.010) << i;
    EXPECT_LT((d.submovements[i].b - truth[i].b).norm(), 0.05 * truth[i].b.norm()) << i;
  }
  EXPECT_LT((d.x0 - start).norm(), 0.003);
  EXPECT_NEAR(d.rms_residual, 0.001, 0.0003);  // the noise
  EXPECT_NEAR((d.Position({5.0}).row(0).transpose() - (start + truth[0].b + truth[1].b)).norm(), 0.0, 0.005);
}

TEST(SubmovementDecomposition, NoiselessProfileIsFittedExactlyAndTheResultIsDeterministic) {
  const std::vector<Truth> truth = {{0.05, 0.5, V({0.4})}, {0.45, 0.4, V({0.2})}};
  std::vector<double> t;
  Eigen::MatrixXd y;
  Synthesize(truth, 0.0, 1, &t, &y);
  DecompositionOptions o;
  o.submovements = 2;
  o.nonnegative = true;
  const Decomposition a = DecomposeSubmovements(t, y, o);
  EXPECT_LT(a.rms_residual, 1e-6);
  EXPECT_NEAR(a.submovements[0].onset_s, 0.05, 1e-4);
  EXPECT_NEAR(a.submovements[1].duration_s, 0.4, 1e-4);
  const Decomposition b = DecomposeSubmovements(t, y, o);
  ASSERT_EQ(a.submovements.size(), b.submovements.size());
  for (std::size_t i = 0; i < a.submovements.size(); ++i) {
    EXPECT_EQ(a.submovements[i].onset_s, b.submovements[i].onset_s);
    EXPECT_EQ(a.submovements[i].b, b.submovements[i].b);
  }
  EXPECT_EQ(a.best_start, b.best_start);
}

TEST(SubmovementDecomposition, OptionsAreValidated) {
  std::string why;
  EXPECT_TRUE(DecompositionOptions{}.IsValid(&why));
  DecompositionOptions o;
  o.submovements = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = DecompositionOptions{};
  o.min_duration_s = 0.5;
  o.max_duration_s = 0.2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace eyecatch::motor
