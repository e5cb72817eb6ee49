#pragma once
// The names in a batch directory (sim/batch.h), shared by the code that writes its manifest and the
// code that verifies it, so that the two cannot disagree on which files a hash covers.

#include <array>
#include <cstdio>
#include <string>
#include <string_view>

namespace eyecatch::sim::internal {

// trials/NNNNNN: the trial index with six digits.
inline std::string TrialName(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", i);
  return buf;
}

// The files at the top of DIR that the manifest hashes when they are present: the batch's identity,
// a sweep setting's overrides, the tables, and a dataset's labels.
inline constexpr std::array<std::string_view, 6> kIndexFiles = {"batch.json",  "setting.json",   "summary.csv",
                                                                  "report.md",   "labels.jsonl",   "annotations.json"};

// Files no hash covers: the manifest itself, the report plot at the top (matplotlib's bytes depend on
// its version) and the pages of `eyecatch report` (made after the batch, from its files), and in each
// trial the wall-clock seconds and the trial's page.
inline constexpr std::array<std::string_view, 3> kUnhashedIndexFiles = {"manifest.json", "report.png", "report.html"};
inline constexpr std::array<std::string_view, 2> kUnhashedTrialFiles = {"timing.json", "report.html"};

inline bool IsUnhashedTrialFile(std::string_view relative_path) {
  for (const std::string_view name : kUnhashedTrialFiles) {
    if (relative_path == name) return true;
  }
  return false;
}

}  // namespace eyecatch::sim::internal
