// eyecatch report DIR [--out FILE]: an HTML page for a trial or batch directory (sim/report_page.h).

#include <cstdio>

#include "sim/report_page.h"
#include "tools/eyecatch/commands.h"

namespace eyecatch::tools {

void AddReportCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string dir;
    sim::ReportOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("report", "write an HTML page for a trial or batch directory");
  cmd->add_option("dir", args->dir, "a trial directory (catch --out) or a batch directory (batch --out)")->required();
  cmd->add_option("--out", args->options.out_file, "the page (default: DIR/report.html)");
  cmd->add_option("--eye-frames", args->options.max_eye_frames, "at most this many eye frames in a trial's strip")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->callback([args, &exit_code] {
    const sim::ReportResult r = sim::WriteReport(args->dir, args->options);
    if (r.batch) {
      std::printf("report: batch page and %d trial page%s -> %s\n", r.trial_pages, r.trial_pages == 1 ? "" : "s",
                  r.page.c_str());
    }
    else std::printf("report: trial page -> %s\n", r.page.c_str());
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
