#pragma once
// One trial from scene to files: runs the closed loop and writes DIR/trial.json, DIR/timeline.csv,
// DIR/motion.bvh (the body's motion, sim/bvh_writer.h), DIR/scene.yaml (the resolved scene), DIR/eye/NNNNNN.png (each with its camera model and eye pose in
// the metadata) and DIR/view.mp4 (third-person, 50 fps); datasets add the AOVs and labels.jsonl. Every file is written atomically, and
// trial.json last: its presence means the trial is complete.

#include <functional>
#include <string>

#include "scenes/scene.h"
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
  // For tests of the numerical guards: "STAGE@T" (ClosedLoop::InjectFault); empty: none.
  std::string inject_fault;
};

TrialResult RunTrial(const scenes::Scene& scene, const RunOptions& options);

}  // namespace eyecatch::sim
