#pragma once
// Sweeps: the grid of settings (the product of every swept key's values) times N trials, every setting
// running the same N throws (trial i is scenes::VaryScene(base, i) whatever the setting), so differences
// between settings are paired. Layout:
//   DIR/settings/NNN/      a batch (sim/batch.h) per setting, its overrides in setting.json
//   DIR/sweep.csv          one row per setting: its values, catch rate with a Wilson interval, errors
//   DIR/report.md          the same as a table, with paired differences against the first setting
// Resumable like a batch: finished trials are kept.

#include <functional>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "scenes/scene_loader.h"

namespace eyecatch::sim {

struct SweepAxis {
  std::string key;                  // scene key
  std::vector<std::string> values;  // YAML values
};

// Splits "key=v1,v2,..." at the commas outside brackets and quotes; throws InputError("--set ...").
SweepAxis ParseSweepAxis(const std::string& argument);

struct SweepOptions {
  std::string out_dir;
  int trials = 1;
  int jobs = 1;
  std::vector<SweepAxis> axes;
  std::function<void(int, int)> progress;  // (trials done, total) over the whole grid
};

// `load` builds the scene of one setting from its overrides (the caller adds its own fixed ones).
void RunSweep(const std::function<scenes::Scene(const std::vector<scenes::Override>&)>& load,
              const SweepOptions& options);

}  // namespace eyecatch::sim
