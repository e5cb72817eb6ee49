#pragma once
// trial.json and timeline.csv (README, "What a trial writes"). Numbers are printed with fixed
// precision so the same trial gives the same bytes.

#include <string>

#include "sim/trial_result.h"

namespace eyecatch::sim {

// With `timing` false the wall-clock fields (wall_s, timing) are left out: what remains is a pure
// function of the scene, byte for byte (batches put the timing in a file of its own).
std::string TrialJson(const TrialResult& result, bool timing = true);
std::string TimingJson(const TrialResult& result);
std::string TimelineCsv(const TrialResult& result);

}  // namespace eyecatch::sim
