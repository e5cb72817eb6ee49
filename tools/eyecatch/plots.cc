#include "tools/eyecatch/plots.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace eyecatch::tools {

namespace fs = std::filesystem;

namespace {
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

bool RunPlotScript(const std::string& script, const std::string& arguments) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path path = exe.parent_path().parent_path() / "share" / "eyecatch" / script;
  const char* python = "/usr/bin/python3";
  if (ec || !fs::exists(path) || !fs::exists(python)) {
    std::fprintf(stderr, "eyecatch: warning: no plots (%s or %s missing)\n", python, path.string().c_str());
    return false;
  }
  const std::string command = std::string(python) + " " + Quote(path.string()) + " " + arguments;
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "eyecatch: warning: the plot script %s failed\n", script.c_str());
    return false;
  }
  return true;
}

}  // namespace eyecatch::tools
