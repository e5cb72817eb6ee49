#pragma once
// Progress on stderr: a line redrawn in place on a terminal, a line every few seconds otherwise.

#include <chrono>
#include <string>

namespace eyecatch::tools {

class Progress {
 public:
  explicit Progress(std::string label);
  // done and total in the caller's units (simulated seconds, trials, frames); `unit` names them. The
  // rate counts from the first update's `done`, so work a resumed run found finished does not count.
  void Update(double done, double total, const char* unit);
  void Finish();
  // A step after the bar (post-processing): "<label>: <what>" on a line of its own.
  void Step(const std::string& what);

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
  double first_done_ = -1.0;  // < 0 until the first update
};

}  // namespace eyecatch::tools
