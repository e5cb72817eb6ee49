#pragma once
// The eyecatch subcommands. Each Add* registers its subcommand and the callback that runs it; the
// callback throws InputError for bad input (exit 2) and returns the exit code otherwise.

#include <functional>

#include <CLI/CLI.hpp>

namespace eyecatch::tools {

// Set by a subcommand's callback: its exit code (0 ok, 1 a failed check or run).
using ExitCode = int;

void AddCatchCommand(CLI::App& app, ExitCode& exit_code);
void AddKeysCommand(CLI::App& app, ExitCode& exit_code);
void AddBatchCommands(CLI::App& app, ExitCode& exit_code);  // batch, verify, merge
void AddSweepCommand(CLI::App& app, ExitCode& exit_code);
void AddDatasetCommand(CLI::App& app, ExitCode& exit_code);
void AddRegressCommand(CLI::App& app, ExitCode& exit_code);
void AddDecomposeCommand(CLI::App& app, ExitCode& exit_code);
void AddRenderCommand(CLI::App& app, ExitCode& exit_code);
void AddDetectCommand(CLI::App& app, ExitCode& exit_code);
void AddPerceptionGridCommand(CLI::App& app, ExitCode& exit_code);
void AddCompareHumanCommand(CLI::App& app, ExitCode& exit_code);
void AddReportCommand(CLI::App& app, ExitCode& exit_code);

}  // namespace eyecatch::tools
