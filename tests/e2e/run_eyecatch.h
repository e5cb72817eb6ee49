#pragma once
// Running the eyecatch program (EYECATCH_EXE) as a user does, for the end-to-end tests.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace eyecatch::testing {

struct RunResult {
  int code;  // exit code; -1 when killed by a signal
  std::string out, err;
};

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs COMMAND through the shell, capturing stdout and stderr (via files named for this process,
// removed afterwards).
inline RunResult RunCommand(const std::string& command) {
  const auto tmp = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid());
  const auto out = tmp / ("eyecatch_test_stdout_" + tag), err = tmp / ("eyecatch_test_stderr_" + tag);
  const std::string cmd = command + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  RunResult r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Runs `eyecatch ARGS` as RunCommand does.
inline RunResult RunEyecatch(const std::string& args) { return RunCommand(std::string(EYECATCH_EXE) + " " + args); }

}  // namespace eyecatch::testing
