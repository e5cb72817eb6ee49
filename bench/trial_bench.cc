// The closed loop's cost per tick on the default scene, split into its stages (user counters are the
// fraction of the tick each stage takes, from the loop's own stage timers).

#include <benchmark/benchmark.h>

#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"

namespace {

void BM_DefaultTrial(benchmark::State& state) {
  const eyecatch::scenes::Scene scene = eyecatch::scenes::DefaultScene();
  double ticks = 0, render = 0, perception = 0, estimator = 0, motor = 0;
  for (auto _ : state) {
    eyecatch::sim::ClosedLoop loop(scene);
    while (loop.Step()) ++ticks;
    ++ticks;
    const auto& t = loop.timing();
    render += t.render_s, perception += t.perception_s, estimator += t.estimator_s, motor += t.motor_s;
  }
  const double total = render + perception + estimator + motor;
  state.counters["ticks_per_s"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
  state.counters["render_frac"] = render / total;
  state.counters["perception_frac"] = perception / total;
  state.counters["estimator_frac"] = estimator / total;
  state.counters["motor_frac"] = motor / total;
}
BENCHMARK(BM_DefaultTrial)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
