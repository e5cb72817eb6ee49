// eyecatch catch [SCENE] [--set k=v]... [--out DIR]: one closed-loop trial.

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "sim/trial_files.h"
#include "sim/trial_runner.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/decomposition_output.h"
#include "tools/eyecatch/plots.h"
#include "tools/eyecatch/progress.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {
namespace {

// A previous catch's outputs in DIR, so that none of them outlives the run that replaces it (a second
// run with fewer frames, or without video or plots): the trial's files, the hand decomposition and
// the trial plot, and the page `eyecatch report` made of it. A user's other files stay.
void RemovePreviousCatch(const std::string& dir) {
  sim::RemoveTrialOutputs(dir);
  constexpr std::array<std::string_view, 4> kCatchFiles = {"hand_decomposition.json", "hand_decomposition.csv",
                                                           "trial.png", "report.html"};
  sim::RemoveOutputFiles(dir, kCatchFiles);
}

}  // namespace

void AddCatchCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    SceneArgs scene;
    std::string out = "out/catch";
    bool quiet = false;
    std::string inject_fault;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("catch", "run one closed-loop trial and write its outputs");
  args->scene.Register(*cmd, false);
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->add_option("--inject-fault", args->inject_fault, "testing: STAGE@T turns a stage NaN (hand_target | gaze)")
      ->group("Testing");
  cmd->callback([args, &exit_code] {
    const scenes::Scene scene = args->scene.Load();  // bad input leaves the previous outputs as they were
    std::optional<sim::InjectedFault> fault;
    if (!args->inject_fault.empty()) fault = sim::ParseInjectedFault(args->inject_fault, "--inject-fault");
    RemovePreviousCatch(args->out);
    Progress progress("catch " + scene.name);
    sim::RunOptions options;
    options.out_dir = args->out;
    options.inject_fault = fault;
    const bool quiet = args->quiet;
    if (!quiet) options.progress = [&](double t, double total) { progress.Update(t, total, "s"); };
    // After the loop the writer thread finishes the queued frames while this one fits the hand.
    std::optional<HandDecomposition> hand;
    options.finishing = [&](const sim::TrialResult& r, int queued) {
      if (!quiet) {
        std::string what = "simulated";
        if (queued > 0) what += "; writing the last " + std::to_string(queued) + " queued outputs";
        if (scene.output.plots) what += queued > 0 ? " while fitting the hand's submovements" : "; fitting the hand's submovements";
        progress.Step(what);
      }
      if (scene.output.plots) hand = FitHandDecomposition(r);
    };
    const sim::TrialResult r = sim::RunTrial(scene, options);
    if (scene.output.plots) {
      if (hand) WriteHandDecomposition(*hand, args->out);
      if (!quiet) progress.Step("plotting trial.png");
      RunPlotScript("plot_trial.py", {args->out});
    }
    progress.Finish();
    if (r.outcome == sim::Outcome::kNumericalFailure) {
      std::printf("numerical failure: %s -> %s\n", r.failure.c_str(), args->out.c_str());
      exit_code = 1;  // a failed run
      return;
    }
    if (r.caught) std::printf("caught at %.3f s", r.catch_time_s);
    else if (r.outcome == sim::Outcome::kDropped) std::printf("dropped at %.3f s (%s)", r.contact_time_s, ToString(r.outcome_reason).c_str());
    else std::printf("missed (%s, closest %.3f m)", ToString(r.outcome_reason).c_str(), r.closest_palm_ball_m);
    std::printf(" | %zu saccades", r.saccades.size());
    if (std::isfinite(r.decision_time_s)) std::printf(" | decision %.3f s (apex %.3f s)", r.decision_time_s, r.apex_time_s);
    std::printf(" | est. RMSE %.3f m | %d frames | %.2f s wall (render %.2f s) -> %s\n", r.position_rmse_m, r.frames,
                r.wall_s, r.timing.render_s, args->out.c_str());
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
