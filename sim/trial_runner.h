#pragma once
// One trial from scene to files: runs the closed loop and writes DIR/trial.json, DIR/timeline.csv,
// DIR/scene.yaml (the resolved scene), DIR/eye/NNNNNN.png (each with its camera model and eye pose in
// the metadata) and DIR/view.mp4 (third-person, 50 fps). Every file is written atomically, and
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
};

TrialResult RunTrial(const scenes::Scene& scene, const RunOptions& options);

}  // namespace eyecatch::sim
