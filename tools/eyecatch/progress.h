#pragma once
// Progress on stderr: a line redrawn in place on a terminal, a line every few seconds otherwise.

#include <chrono>
#include <string>

namespace eyecatch::tools {

class Progress {
 public:
  explicit Progress(std::string label);
  // done and total in the caller's units (simulated seconds, trials, frames); `unit` names them.
  void Update(double done, double total, const char* unit);
  void Finish();

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace eyecatch::tools
