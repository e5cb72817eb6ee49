// The closed loop's cost per tick on the default scene, split into its stages (user counters are the
// fraction of the tick each stage takes, from the loop's own stage timers). BM_AdaptivePairedTrial runs
// the default trial with full sampling and with adaptive sampling (the default) alternately: ticks per
// second of each, their ratio (the median over pairs) and the eye frames' rays per frame.
// BM_CatchOutputsPaired runs the default trial with catch's outputs (eye PNGs, the third-person video)
// alternately written on the loop's thread after each tick (the previous path) and by the writer thread:
// times real time of each (simulated / wall seconds, outputs included), their ratio, and the seconds
// the outputs added to the trial (timing.output_s). BM_BinocularPairedTrial: two eyes against one.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/median.h"
#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"
#include "sim/trial_runner.h"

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

// One trial's wall time, ticks and result.
struct Run {
  double seconds = 0, ticks = 0;
  eyecatch::sim::TrialResult result;
};
Run RunTrial(const eyecatch::scenes::Scene& scene) {
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  eyecatch::sim::ClosedLoop loop(scene);
  while (loop.Step()) ++r.ticks;
  ++r.ticks;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.result = loop.Result();
  return r;
}

void BM_AdaptivePairedTrial(benchmark::State& state) {
  eyecatch::scenes::Scene full = eyecatch::scenes::DefaultScene(), adaptive = full;
  full.eye.adaptive_sampling = false;
  adaptive.eye.adaptive_sampling = true;
  std::vector<double> ratios;
  double full_s = 0, adaptive_s = 0, full_ticks = 0, adaptive_ticks = 0;
  Run f, a;
  for (auto _ : state) {
    f = RunTrial(full);
    a = RunTrial(adaptive);
    full_s += f.seconds, adaptive_s += a.seconds, full_ticks += f.ticks, adaptive_ticks += a.ticks;
    ratios.push_back((a.ticks / a.seconds) / (f.ticks / f.seconds));
  }
  const double frames_full = f.result.frames, frames = a.result.frames;
  state.counters["ticks_per_s_full"] = full_ticks / full_s;
  state.counters["ticks_per_s_adaptive"] = adaptive_ticks / adaptive_s;
  state.counters["adaptive_over_full"] = eyecatch::Median(ratios);
  state.counters["primary_per_frame_full"] = static_cast<double>(f.result.rays.primary) / frames_full;
  state.counters["primary_per_frame_adaptive"] = static_cast<double>(a.result.rays.primary) / frames;
  state.counters["shadow_per_frame_full"] = static_cast<double>(f.result.rays.shadow) / frames_full;
  state.counters["shadow_per_frame_adaptive"] = static_cast<double>(a.result.rays.shadow) / frames;
}
BENCHMARK(BM_AdaptivePairedTrial)->Unit(benchmark::kMillisecond)->Iterations(4);

// Two eyes against one, alternately in the same run: a binocular trial's seconds per tick over a
// monocular one's (the median over pairs; the bar: below 2), and the rays per frame of each.
void BM_BinocularPairedTrial(benchmark::State& state) {
  eyecatch::scenes::Scene one = eyecatch::scenes::DefaultScene(), two = one;
  two.eye.binocular = true;
  std::vector<double> ratios;
  Run m, b;
  for (auto _ : state) {
    m = RunTrial(one);
    b = RunTrial(two);
    ratios.push_back((b.seconds / b.ticks) / (m.seconds / m.ticks));
  }
  state.counters["binocular_over_monocular"] = eyecatch::Median(ratios);
  state.counters["primary_per_tick_one_eye"] = static_cast<double>(m.result.rays.primary) / m.result.frames;
  state.counters["primary_per_tick_two_eyes"] = static_cast<double>(b.result.rays.primary) / b.result.frames;
}
BENCHMARK(BM_BinocularPairedTrial)->Unit(benchmark::kMillisecond)->Iterations(4);

void BM_CatchOutputsPaired(benchmark::State& state) {
  // Arg: the threads the loop may use (0: all cores, as catch; 1: as each trial of a batch).
  std::optional<tbb::global_control> limit;
  if (state.range(0) > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, state.range(0));
  eyecatch::scenes::Scene scene = eyecatch::scenes::DefaultScene();
  scene.output.plots = false;  // drawn by catch after the trial, by Python
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "eyecatch_bench_catch_outputs";
  std::vector<double> ratios;
  double realtime[2] = {0, 0}, output_s[2] = {0, 0}, writer_s[2] = {0, 0};
  for (auto _ : state) {
    double wall[2];
    for (int k = 0; k < 2; ++k) {
      std::filesystem::remove_all(dir);
      eyecatch::sim::RunOptions o;
      o.out_dir = dir.string();
      o.writer_queue = k == 0 ? 0 : 8;
      const eyecatch::sim::TrialResult r = eyecatch::sim::RunTrial(scene, o);
      wall[k] = r.wall_s;
      realtime[k] += r.sim_time_s / r.wall_s;
      output_s[k] += r.timing.output_s;
      const auto& w = r.timing.writer;
      writer_s[k] += w.third_person_s + w.video_s + w.png_s + w.exr_s + w.labels_s;
    }
    ratios.push_back(wall[0] / wall[1]);
  }
  std::filesystem::remove_all(dir);
  const double n = static_cast<double>(state.iterations());
  state.counters["x_realtime_before"] = realtime[0] / n;
  state.counters["x_realtime_writer"] = realtime[1] / n;
  state.counters["writer_speedup"] = eyecatch::Median(ratios);
  state.counters["output_s_before"] = output_s[0] / n;
  state.counters["output_s_writer"] = output_s[1] / n;
  state.counters["outputs_work_s"] = (writer_s[0] + writer_s[1]) / (2 * n);
}
BENCHMARK(BM_CatchOutputsPaired)->Arg(0)->Arg(1)->ArgName("threads")->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
