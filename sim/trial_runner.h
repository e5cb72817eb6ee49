#pragma once
// One trial from scene to files: runs the closed loop and writes DIR/trial.json, DIR/timeline.csv,
// DIR/motion.bvh (the body's motion, sim/bvh_writer.h), DIR/scene.yaml (the resolved scene), DIR/eye/NNNNNN.png (each with its camera model and eye pose in
// the metadata) and DIR/view.mp4 (third-person, 50 fps); datasets add the AOVs and labels.jsonl. Every file is written atomically, and
// trial.json last: its presence means the trial is complete.

#include <functional>
#include <optional>
#include <string>

#include "render/image_io.h"
#include "scenes/scene.h"
#include "sim/closed_loop.h"
#include "sim/trial_result.h"

namespace eyecatch::sim {

struct RunOptions {
  std::string out_dir;  // empty: nothing is written
  // Called after every tick with (simulated time, duration).
  std::function<void(double, double)> progress;
  // False: trial.json holds no wall-clock fields, which go to timing.json (batches: reproducible bytes).
  bool timing_in_trial_json = true;
  // Datasets: every `dataset_every`-th eye frame with its depth and object-id AOVs (EXR) and its label
  // (sim/frame_label.h) in DIR/labels.jsonl.
  bool dataset = false;
  int dataset_every = 1;
  // For tests of the numerical guards (ClosedLoop::InjectFault); none by default.
  std::optional<InjectedFault> inject_fault;
  // The eye frames, AOVs, labels and the video's third-person frames are rendered, encoded and
  // written on a writer thread (sim/output_queue.h) while the loop runs, holding at most this many
  // frames; 0: on the loop's thread after each tick (the previous path, for benches and tests). The
  // files are the same bytes either way.
  int writer_queue = 8;
  render::Compression compression = render::Compression::kFast;  // of the PNGs and EXRs (lossless either way)
  // Called once after the loop, on the caller's thread, with the result (all but its timing) and the
  // number of outputs still queued, before waiting for them: work that needs only the result (catch's
  // hand decomposition) overlaps the writer thread's last frames.
  std::function<void(const TrialResult&, int)> finishing;
};

TrialResult RunTrial(const scenes::Scene& scene, const RunOptions& options);

}  // namespace eyecatch::sim
