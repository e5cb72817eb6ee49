#pragma once
// trial.json and timeline.csv (DESIGN.md, "What a trial writes"). Numbers are printed with fixed
// precision so the same trial gives the same bytes.

#include <string>

#include "sim/trial_result.h"

namespace eyecatch::sim {

std::string TrialJson(const TrialResult& result);
std::string TimelineCsv(const TrialResult& result);

}  // namespace eyecatch::sim
