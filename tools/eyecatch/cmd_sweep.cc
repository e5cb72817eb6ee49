// eyecatch sweep SCENE --set key=v1,v2,... [--set ...] --trials N --out DIR: a noise study.

#include <cstdio>
#include <thread>

#include "sim/sweep.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/plots.h"
#include "tools/eyecatch/progress.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {

void AddSweepCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    SceneArgs scene;  // its --set: swept keys (several values) and fixed ones (one value)
    int trials = 0, jobs = 0;
    std::string out;
    bool quiet = false, no_plots = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("sweep", "the grid of settings times N paired trials, with a report");
  a->scene.Register(*cmd, true);
  cmd->add_option("--trials", a->trials, "trials per setting")->required()->check(CLI::Range(1, 1000000));
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--jobs", a->jobs, "trials run in parallel (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--no-plots", a->no_plots, "skip the report plots");
  cmd->add_flag("--quiet", a->quiet, "no progress");
  cmd->callback([a, &exit_code] {
    sim::SweepOptions o;
    o.out_dir = a->out;
    o.trials = a->trials;
    o.jobs = a->jobs > 0 ? a->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    SceneArgs fixed = a->scene;
    fixed.sets.clear();
    for (const auto& s : a->scene.sets) {
      sim::SweepAxis axis = sim::ParseSweepAxis(s);
      if (axis.values.size() > 1) {
        o.axes.push_back(std::move(axis));
      } else {
        fixed.sets.push_back(s);
      }
    }
    Progress progress("sweep");
    if (!a->quiet) o.progress = [&](int done, int total) { progress.Update(done, total, "trials"); };
    sim::RunSweep([&](const std::vector<scenes::Override>& setting) { return fixed.Load(setting); }, o);
    progress.Finish();
    if (!a->no_plots) RunPlotScript("plot_sweep.py", {a->out});
    std::printf("sweep: %zu keys swept, %d trials per setting -> %s (report.md, sweep.csv)\n", o.axes.size(), o.trials,
                a->out.c_str());
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
