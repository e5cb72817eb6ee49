#pragma once
// The simulated person beside published human experiments. Each experiment is a batch of seeded
// throws on the default scene (sim/batch.h: a real batch directory, the same bytes as the `eyecatch
// batch` command it prints); each finding compares one published result with the figure its
// experiments give, as an inequality with the margin it states. The README's table "Compared with
// human catching" is HumanComparisonMarkdown of these; a test checks it against the command.

#include <functional>
#include <string>
#include <vector>

namespace eyecatch::sim {

struct HumanExperiment {
  std::string id;                 // also its directory under the output
  std::vector<std::string> sets;  // --set KEY=VALUE on the default scene
  std::string vary;               // --vary (inline YAML)
  int trials = 0;
};

// Natural underhand throws (3.5-7 m, 0.8-1.5 s flights, arriving within reach), the same with a fixed
// 1.2 s flight seen whole, its last 200 ms hidden, only its last 200 ms seen, a 500 ms blank mid-flight,
// and throws from 8 m with 1.0, 0.75 and 0.5 s flights.
std::vector<HumanExperiment> HumanExperiments();
// `eyecatch batch scenes/default.yaml ...` for the experiment, its output under `out_dir`.
std::string BatchCommand(const HumanExperiment& e, const std::string& out_dir);

struct HumanFinding {
  std::string human;      // the published result
  std::string source;
  std::string simulated;  // the simulated figure, in words and numbers
  std::string test;       // the inequality that must hold, with its margin
  std::string experiments;  // the ids it is computed from
  bool holds = false;
};

struct HumanComparisonOptions {
  std::string out_dir;
  int jobs = 1;
  std::function<void(int done, int total)> progress;  // trials, over all experiments
};

// Runs (or resumes) every experiment's batch under out_dir, then scores the findings.
std::vector<HumanFinding> CompareWithHumans(const HumanComparisonOptions& options);
std::string HumanComparisonMarkdown(const std::vector<HumanFinding>& findings);

}  // namespace eyecatch::sim
