#pragma once
// The program's data (plot scripts, reference frames and trials, scenes) lives in share/eyecatch
// beside its bin directory, in the build tree (bin/, share/eyecatch/) as in an install prefix
// (cmake --install: P/bin/eyecatch, P/share/eyecatch/), so a relocated install still finds it.

#include <filesystem>

namespace eyecatch::tools {

// <directory of the running executable>/../share/eyecatch; empty if /proc/self/exe cannot be read.
std::filesystem::path DataDir();

// The default reference directory of `regress`: tests/golden of the source tree the program is run
// from, else the program's own copy (DataDir()/golden: installed, or in the build tree a link to its
// checkout's), else tests/golden (which then reports as missing).
std::filesystem::path DefaultGoldenDir();

}  // namespace eyecatch::tools
