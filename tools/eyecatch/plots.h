#pragma once
// Plots are drawn by matplotlib scripts shipped next to the program (share/eyecatch), run with
// /usr/bin/python3 (Debian's, which has python3-matplotlib).

#include <string>

namespace eyecatch::tools {

// Runs share/eyecatch/<script> with the arguments; returns false (with a warning printed) when the
// script or Python is missing or fails. Plots are a convenience, never a reason to fail a run.
bool RunPlotScript(const std::string& script, const std::string& arguments);

}  // namespace eyecatch::tools
