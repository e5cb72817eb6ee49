#pragma once
// The tables and text of a batch: summary.csv (one row per trial) and report.md (catch rate with a
// Wilson confidence interval; distributions of the estimation error, catch time and decision time
// relative to the apex). Built from the trials' trial.json, so they never depend on how the batch ran.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace eyecatch::sim {

struct Proportion {
  int k = 0, n = 0;
  double p = 0.0, lo = 0.0, hi = 0.0;  // estimate and 95% Wilson interval
};
Proportion WilsonInterval(int k, int n, double z = 1.959963984540054);

// What summary.csv and report.md read of a trial.json (a batch keeps this much per trial, not the whole
// file: its memory stays flat over any number of trials): its index, outcome, times, the estimator's
// and the observer's figures, the throw, and the saccades' count as "saccade_count".
nlohmann::ordered_json BatchRow(const nlohmann::ordered_json& trial, int index);

// Each element: a BatchRow.
std::string SummaryCsv(const std::vector<nlohmann::ordered_json>& trials);
std::string ReportMarkdown(const nlohmann::ordered_json& identity, const std::vector<nlohmann::ordered_json>& trials);

}  // namespace eyecatch::sim
