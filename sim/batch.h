#pragma once
// Batches: N closed-loop trials of one base scene, trial i being scenes::VaryScene(base, i). Layout:
//   DIR/batch.json             what this directory holds (base scene hash, trial count, shard)
//   DIR/trials/NNNNNN/         one finished trial: scene.yaml, trial.json, timeline.csv, timing.json
//   DIR/summary.csv, report.md one row per trial; catch rate with a confidence interval, distributions
//   DIR/manifest.json          build, Embree ISA, every finished trial with its seed and the hash of
//                              each of its files, and the hash of each file above (and of a sweep's
//                              setting.json, a dataset's labels.jsonl and annotations.json)
// A trial is written into DIR/trials/.NNNNNN.partial and renamed into place when complete, so running
// the same command again skips finished trials, and a run killed at any moment (even kill -9) and
// restarted ends with the same bytes as an uninterrupted one. Every file is a pure function of the
// scene and the trial index, except timing.json (wall-clock seconds), which no hash covers.
// Trials run in parallel over `jobs` workers, each trial single-threaded: the bytes never depend on
// the number of jobs.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "scenes/scene.h"

namespace eyecatch::sim {

// The I-th of K disjoint slices of the trials: [I N / K, (I + 1) N / K).
struct Shard {
  int index = 0;
  int count = 1;

  // "I/K" with 0 <= I < K; throws InputError(where, ...) otherwise.
  static Shard Parse(const std::string& text, const std::string& where);
  std::string ToString() const { return std::to_string(index) + "/" + std::to_string(count); }
  int Begin(int trials) const { return static_cast<int>(std::int64_t{index} * trials / count); }
  int End(int trials) const { return static_cast<int>(std::int64_t{index + 1} * trials / count); }
};

struct BatchOptions {
  std::string out_dir;
  int trials = 1;
  int jobs = 1;
  Shard shard;
  bool eye_frames = false;  // also write each trial's eye frames
  bool dataset = false;     // eye frames with AOVs and labels (sim/dataset.h)
  int dataset_every = 1;
  // For each trial (sim/trial_runner.h): the writer thread's queue (0: no writer thread) and the
  // images' compression.
  int writer_queue = 8;
  render::Compression compression = render::Compression::kFast;
  // Called as trials finish (or are found finished) with (done, total) of this shard.
  std::function<void(int, int)> progress;
  // Writes more index files at the top of DIR (a dataset's labels), after the trials and before the
  // manifest, which hashes them; nothing when empty.
  std::function<void(const std::string& dir)> write_index;
};

struct BatchResult {
  int ran = 0;      // trials run now
  int skipped = 0;  // trials found finished
};

// Throws InputError for a bad directory (unwritable, or holding another batch).
BatchResult RunBatch(const scenes::Scene& base, const BatchOptions& options);

// Rebuilds summary.csv, report.md, then (through `write_index`) any other index file, and last
// DIR/manifest.json from the finished trials on disk.
void WriteBatchIndex(const std::string& dir, const std::function<void(const std::string& dir)>& write_index = {});

// Re-hashes every file the manifest lists and looks for files it does not list (anywhere in DIR but
// the unhashed report.png and the trials' timing.json). `problems` gets one line per file: "changed: ",
// "missing: " or "not in the manifest: " and its path relative to DIR; true when there are none.
// Throws InputError when DIR is not a batch or its manifest is malformed. (sim/batch_verify.cc)
bool VerifyBatch(const std::string& dir, std::vector<std::string>* problems, int* files_checked);

// Joins shard directories of one batch into `out_dir`, equal byte for byte to an unsharded run.
// Refuses (InputError naming the shard and trial) shards of different batches, overlapping shards and
// gaps: the union must be every trial exactly once.
void MergeBatches(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace eyecatch::sim
