// eyecatch compare-human [--out DIR] [--jobs N]: the simulated person beside published human
// experiments (sim/human_comparison.h). Runs (or resumes) each experiment's batch under DIR and prints
// the findings' table (the README's "Compared with human catching"), then each experiment's batch
// command; exit 1 when a finding does not hold.

#include <cstdio>
#include <thread>

#include "sim/human_comparison.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/progress.h"

namespace eyecatch::tools {

void AddCompareHumanCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string out = "out/human";
    int jobs = 0;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("compare-human", "the simulated person beside published human experiments");
  cmd->add_option("--out", a->out, "where the experiments' batches go (out/human)");
  cmd->add_option("--jobs", a->jobs, "trials run in parallel (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    sim::HumanComparisonOptions o;
    o.out_dir = a->out;
    o.jobs = a->jobs > 0 ? a->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    Progress progress("compare-human");
    if (!a->quiet) o.progress = [&](int done, int total) { progress.Update(done, total, "trials"); };
    const std::vector<sim::HumanFinding> findings = sim::CompareWithHumans(o);
    progress.Finish();
    std::fputs(sim::HumanComparisonMarkdown(findings).c_str(), stdout);
    std::printf("\n");
    for (const auto& e : sim::HumanExperiments()) std::printf("    %s\n", sim::BatchCommand(e, a->out).c_str());
    bool all = true;
    for (const auto& f : findings) all = all && f.holds;
    exit_code = all ? 0 : 1;
  });
}

}  // namespace eyecatch::tools
