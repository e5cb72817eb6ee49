#pragma once
// Plots are drawn by matplotlib scripts shipped next to the program (share/eyecatch), run with
// /usr/bin/python3 (Debian's, which has python3-matplotlib).

#include <string>
#include <vector>

namespace eyecatch::tools {

// Runs share/eyecatch/<script> with the arguments, each passed as one argument as it is (no shell: a
// directory named with quotes, spaces or '$' is just a name); waits for it. Returns false (with a
// warning printed) when the script or Python is missing or fails. Plots are a convenience, never a
// reason to fail a run.
bool RunPlotScript(const std::string& script, const std::vector<std::string>& arguments);

}  // namespace eyecatch::tools
