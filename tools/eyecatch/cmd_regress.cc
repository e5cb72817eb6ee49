// eyecatch regress [--golden DIR] [--update] [--report DIR] [--set k=v]...: image-based regression.

#include <cstdio>

#include "sim/regression.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {

void AddRegressCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    SceneArgs scene;
    sim::RegressOptions options;
  };
  auto a = std::make_shared<Args>();
  a->options.golden_dir = "tests/golden";
  a->options.report_dir = "out/regress";
  CLI::App* cmd = app.add_subcommand(
      "regress", "render reference frames and run reference trials; compare with stored references");
  a->scene.Register(*cmd, false);
  cmd->add_option("--golden", a->options.golden_dir, "reference directory")->capture_default_str();
  cmd->add_option("--report", a->options.report_dir, "where a failure's images and index.html go")->capture_default_str();
  cmd->add_flag("--update", a->options.update, "rewrite the references deliberately");
  cmd->add_flag("--report-always", a->options.write_report_always, "write the report even when everything passes");
  cmd->add_option("--fail", a->options.image.fail, "per-channel failure threshold (0..1)")->capture_default_str();
  cmd->add_option("--fail-percent", a->options.image.fail_percent, "allowed failing pixels (%)")->capture_default_str();
  cmd->add_option("--hard-fail", a->options.image.hard_fail, "fail if any channel differs by more")->capture_default_str();
  cmd->callback([a, &exit_code] {
    const sim::RegressResult r = sim::RunRegression(a->scene.Load(), a->options);
    if (a->options.update) {
      std::printf("references written to %s: %d frames, %d trials\n", a->options.golden_dir.c_str(), r.frames, r.trials);
      exit_code = 0;
      return;
    }
    for (const auto& f : r.failures) std::printf("FAILED %s\n", f.c_str());
    std::printf("%s: %d frames, %d trials, %zu failures%s\n", r.ok() ? "ok" : "FAILED", r.frames, r.trials,
                r.failures.size(), r.ok() ? "" : (" (see " + a->options.report_dir + "/index.html)").c_str());
    exit_code = r.ok() ? 0 : 1;
  });
}

}  // namespace eyecatch::tools
