// Batch throughput on the default scene: trials per second with 1 and 2 jobs measured in the same run
// (speedup counter: the target is >= 1.8 on 2 cores), and dataset frames per second including the
// PNG and EXR writing.
//
// BM_DatasetPaired runs the same 2-job dataset alternately the previous way (each trial writes on its
// loop's thread, PNG and EXR at their small settings) and the current way (a writer thread per trial,
// fast compression), and in between with the writer thread but the small settings, to tell the two
// apart. BM_DatasetFrameCost splits one dataset trial's time per frame into its parts (no writer
// thread: every part on one thread, nothing overlapped) for each compression.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/median.h"
#include "scenes/scene_loader.h"
#include "sim/batch.h"
#include "sim/dataset.h"
#include "sim/trial_runner.h"

namespace {

namespace fs = std::filesystem;
using eyecatch::Median;
using eyecatch::render::Compression;

double TimeBatch(const eyecatch::scenes::Scene& scene, int trials, int jobs) {
  const fs::path dir = fs::temp_directory_path() / ("eyecatch_bench_batch_" + std::to_string(jobs));
  fs::remove_all(dir);
  eyecatch::sim::BatchOptions o;
  o.out_dir = dir.string();
  o.trials = trials;
  o.jobs = jobs;
  const auto t0 = std::chrono::steady_clock::now();
  eyecatch::sim::RunBatch(scene, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::remove_all(dir);
  return s;
}

void BM_BatchJobs1vs2(benchmark::State& state) {
  const auto scene = eyecatch::scenes::DefaultScene();
  const int trials = static_cast<int>(state.range(0));
  double one = 0, two = 0;
  for (auto _ : state) {
    one += TimeBatch(scene, trials, 1);
    two += TimeBatch(scene, trials, 2);
  }
  const double n = static_cast<double>(state.iterations()) * trials;
  state.counters["trials_per_s_jobs1"] = n / one;
  state.counters["trials_per_s_jobs2"] = n / two;
  state.counters["speedup_jobs2"] = one / two;
}
BENCHMARK(BM_BatchJobs1vs2)->Arg(4)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// One dataset of `trials` trials with 2 jobs: labelled frames and seconds.
struct DatasetRun {
  double frames = 0, seconds = 0;
};
DatasetRun TimeDataset(const eyecatch::scenes::Scene& scene, int trials, int writer_queue, Compression compression) {
  const fs::path dir = fs::temp_directory_path() / "eyecatch_bench_dataset";
  fs::remove_all(dir);
  eyecatch::sim::DatasetOptions o;
  o.batch.out_dir = dir.string();
  o.batch.trials = trials;
  o.batch.jobs = 2;
  o.batch.writer_queue = writer_queue;
  o.compression = compression;
  o.coco = true;
  DatasetRun r;
  const auto t0 = std::chrono::steady_clock::now();
  eyecatch::sim::RunDataset(scene, o);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(dir / "labels.jsonl");
  for (std::string line; std::getline(in, line);) ++r.frames;
  fs::remove_all(dir);
  return r;
}

void BM_DatasetFrames(benchmark::State& state) {
  const auto scene = eyecatch::scenes::DefaultScene();
  double frames = 0;
  for (auto _ : state) frames += TimeDataset(scene, 2, 8, Compression::kFast).frames;
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DatasetFrames)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_DatasetPaired(benchmark::State& state) {
  const auto scene = eyecatch::scenes::DefaultScene();
  const int trials = static_cast<int>(state.range(0));
  std::vector<double> ratio, writer_ratio;
  DatasetRun before, writer, now;
  for (auto _ : state) {
    const DatasetRun b = TimeDataset(scene, trials, 0, Compression::kSmall);
    const DatasetRun w = TimeDataset(scene, trials, 8, Compression::kSmall);
    const DatasetRun n = TimeDataset(scene, trials, 8, Compression::kFast);
    ratio.push_back(b.seconds / n.seconds);
    writer_ratio.push_back(b.seconds / w.seconds);
    for (auto [sum, r] : {std::pair{&before, b}, std::pair{&writer, w}, std::pair{&now, n}}) {
      sum->frames += r.frames, sum->seconds += r.seconds;
    }
  }
  state.counters["frames_per_s_before"] = before.frames / before.seconds;
  state.counters["frames_per_s_writer_small"] = writer.frames / writer.seconds;
  state.counters["frames_per_s_now"] = now.frames / now.seconds;
  state.counters["writer_over_before"] = Median(writer_ratio);
  state.counters["now_over_before"] = Median(ratio);
}
BENCHMARK(BM_DatasetPaired)->Arg(4)->Iterations(3)->Unit(benchmark::kSecond)->UseRealTime();

// Milliseconds per dataset frame of each part, one trial on one thread (the loop's stages from its
// timers, the outputs from the writer's; every frame of the trial is a dataset frame).
void BM_DatasetFrameCost(benchmark::State& state) {
  const auto compression = static_cast<Compression>(state.range(0));
  eyecatch::scenes::Scene scene = eyecatch::scenes::DefaultScene();
  const fs::path dir = fs::temp_directory_path() / "eyecatch_bench_frame_cost";
  eyecatch::sim::StageTiming sum;
  double frames = 0, wall = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    eyecatch::sim::RunOptions o;
    o.out_dir = dir.string();
    o.dataset = true;
    o.writer_queue = 0;
    o.compression = compression;
    scene.output.eye_frames = false;
    scene.output.video = false;
    scene.output.plots = false;
    const eyecatch::sim::TrialResult r = eyecatch::sim::RunTrial(scene, o);
    frames += r.frames, wall += r.wall_s;
    sum.render_s += r.timing.render_s, sum.perception_s += r.timing.perception_s;
    sum.estimator_s += r.timing.estimator_s, sum.motor_s += r.timing.motor_s, sum.output_s += r.timing.output_s;
    sum.writer.png_s += r.timing.writer.png_s, sum.writer.exr_s += r.timing.writer.exr_s;
    sum.writer.labels_s += r.timing.writer.labels_s;
  }
  fs::remove_all(dir);
  const double ms = 1e3 / frames;
  state.counters["render_ms"] = sum.render_s * ms;
  state.counters["perception_ms"] = sum.perception_s * ms;
  state.counters["estimator_motor_ms"] = (sum.estimator_s + sum.motor_s) * ms;
  state.counters["png_ms"] = sum.writer.png_s * ms;
  state.counters["exr_ms"] = sum.writer.exr_s * ms;
  state.counters["labels_ms"] = sum.writer.labels_s * ms;
  state.counters["other_output_ms"] = (sum.output_s - sum.writer.png_s - sum.writer.exr_s - sum.writer.labels_s) * ms;
  state.counters["wall_ms"] = wall * ms;
}
BENCHMARK(BM_DatasetFrameCost)
    ->Arg(static_cast<int>(Compression::kSmall))
    ->Arg(static_cast<int>(Compression::kFast))
    ->ArgName("fast")
    ->Iterations(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
