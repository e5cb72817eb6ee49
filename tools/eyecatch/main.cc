// eyecatch: the command line. Exit 0 on success, 1 on a failed check or run, 2 on bad input (with a
// message naming the file, key or argument).

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "tools/eyecatch/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"eyecatch: a person catching a thrown ball, with ray-traced vision in the loop"};
  app.require_subcommand(1);
  app.fallthrough();
  app.set_version_flag("--version", std::string("eyecatch ") + EYECATCH_VERSION);
  app.set_help_all_flag("--help-all", "print every command's options");
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (default: all cores); outputs never depend on it")
      ->check(CLI::Range(0, 1024));

  eyecatch::tools::ExitCode exit_code = 0;
  eyecatch::tools::AddCatchCommand(app, exit_code);
  eyecatch::tools::AddKeysCommand(app, exit_code);
  eyecatch::tools::AddBatchCommands(app, exit_code);
  eyecatch::tools::AddSweepCommand(app, exit_code);
  eyecatch::tools::AddDatasetCommand(app, exit_code);
  eyecatch::tools::AddRegressCommand(app, exit_code);
  eyecatch::tools::AddDecomposeCommand(app, exit_code);
  eyecatch::tools::AddRenderCommand(app, exit_code);
  eyecatch::tools::AddDetectCommand(app, exit_code);
  eyecatch::tools::AddPerceptionGridCommand(app, exit_code);
  eyecatch::tools::AddCompareHumanCommand(app, exit_code);
  eyecatch::tools::AddReportCommand(app, exit_code);

  std::unique_ptr<tbb::global_control> limit;
  app.parse_complete_callback([&] {
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message naming the argument
    return 2;
  } catch (const eyecatch::InputError& e) {
    std::fprintf(stderr, "eyecatch: %s\n", e.what());
    return 2;
  }
  return exit_code;
}
