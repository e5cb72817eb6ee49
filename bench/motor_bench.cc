// Motor costs, as ratios within one run: the per-tick body IK (the report's three solves with the palm
// normal) against a single position-only solve, and a submovement decomposition per start.

#include <benchmark/benchmark.h>

#include "motor/body_ik.h"
#include "motor/min_jerk.h"
#include "motor/submovement_decomposition.h"

namespace {

using eyecatch::motor::IkOptions;
using eyecatch::motor::PalmTarget;
using eyecatch::scenes::Side;

// A reach from rest toward a ready pose over 40 ticks of 20 ms, each solved from the previous posture.
template <typename Solve>
void Reach(benchmark::State& state, Solve solve, bool normal) {
  const eyecatch::scenes::Humanoid body{eyecatch::scenes::CharacterOptions{}};
  const Eigen::Vector3d p0 = body.PalmPosition_W(body.ForwardKinematics(body.rest()), Side::kRight);
  const Eigen::Vector3d n0 = body.PalmNormal_W(body.ForwardKinematics(body.rest()), Side::kRight);
  const Eigen::Vector3d p1(0.5, -0.1, 1.45), n1 = Eigen::Vector3d(0.55, 0.05, 0.83).normalized();
  for (auto _ : state) {
    eyecatch::scenes::JointVector q = body.rest();
    for (int k = 1; k <= 40; ++k) {
      const double a = eyecatch::motor::MinJerkPosition(0, 40, k);
      PalmTarget target{(1 - a) * p0 + a * p1, std::nullopt};
      if (normal) target.normal_W = ((1 - a) * n0 + a * n1).normalized();
      q = solve(body, q, target).q;
    }
    benchmark::DoNotOptimize(q);
  }
  state.counters["ticks_per_s"] = benchmark::Counter(40.0 * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_IkPositionOnlySingleSolve(benchmark::State& state) {  // the baseline
  Reach(state, [](const auto& body, const auto& q, const PalmTarget& t) {
    return eyecatch::motor::SolvePalmIk(body, q, Side::kRight, t, IkOptions{});
  }, false);
}
BENCHMARK(BM_IkPositionOnlySingleSolve);

void BM_IkBodyWithPalmNormal(benchmark::State& state) {
  Reach(state, [](const auto& body, const auto& q, const PalmTarget& t) {
    return eyecatch::motor::SolveBodyIk(body, q, Side::kRight, t, IkOptions{});
  }, true);
}
BENCHMARK(BM_IkBodyWithPalmNormal);

// Three overlapping bells in a 1.2 s speed profile at 100 Hz; state.range(0) starts.
void BM_DecomposeThreeBells(benchmark::State& state) {
  std::vector<double> t(121);
  Eigen::MatrixXd y(121, 1);
  const double t0[3] = {0.10, 0.35, 0.60}, T[3] = {0.40, 0.30, 0.45}, a[3] = {0.30, 0.15, 0.25};
  for (int k = 0; k < 121; ++k) {
    t[k] = 0.01 * k;
    y(k, 0) = 0;
    for (int i = 0; i < 3; ++i) y(k, 0) += a[i] * eyecatch::motor::MinJerkVelocity(t0[i], t0[i] + T[i], t[k]);
  }
  eyecatch::motor::DecompositionOptions o;
  o.submovements = 3;
  o.nonnegative = true;
  o.starts = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(eyecatch::motor::DecomposeSubmovements(t, y, o));
}
BENCHMARK(BM_DecomposeThreeBells)->Arg(1)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
