// Batch throughput on the default scene: trials per second with 1 and 2 jobs measured in the same run
// (speedup counter: the target is >= 1.8 on 2 cores), and dataset frames per second including the
// PNG and EXR writing.

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "scenes/scene_loader.h"
#include "sim/batch.h"
#include "sim/dataset.h"

namespace {

namespace fs = std::filesystem;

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

void BM_DatasetFrames(benchmark::State& state) {
  const auto scene = eyecatch::scenes::DefaultScene();
  const fs::path dir = fs::temp_directory_path() / "eyecatch_bench_dataset";
  double frames = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    eyecatch::sim::DatasetOptions o;
    o.batch.out_dir = dir.string();
    o.batch.trials = 2;
    o.batch.jobs = 2;
    o.coco = true;
    eyecatch::sim::RunDataset(scene, o);
    std::ifstream in(dir / "labels.jsonl");
    for (std::string line; std::getline(in, line);) ++frames;
  }
  fs::remove_all(dir);
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DatasetFrames)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
