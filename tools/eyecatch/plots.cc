#include "tools/eyecatch/plots.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "tools/eyecatch/data_dir.h"

extern char** environ;

namespace eyecatch::tools {

namespace fs = std::filesystem;

namespace {

// Runs `exe` with `args` (args[0] included) and waits: its exit status, or -1 when it could not start
// or was killed.
int Spawn(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = ::posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ);
  if (error != 0) {
    std::fprintf(stderr, "eyecatch: warning: cannot start %s: %s\n", exe.c_str(), std::strerror(error));
    return -1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool RunPlotScript(const std::string& script, const std::vector<std::string>& arguments) {
  const fs::path data = DataDir();
  const fs::path path = data / script;
  const std::string python = "/usr/bin/python3";
  if (data.empty() || !fs::exists(path) || !fs::exists(python)) {
    std::fprintf(stderr, "eyecatch: warning: no plots (%s or %s missing)\n", python.c_str(), path.string().c_str());
    return false;
  }
  std::vector<std::string> args = {python, path.string()};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::fflush(nullptr);  // the child's output must come after ours, not before what we buffered
  if (Spawn(python, args) != 0) {
    std::fprintf(stderr, "eyecatch: warning: the plot script %s failed\n", script.c_str());
    return false;
  }
  return true;
}

}  // namespace eyecatch::tools
