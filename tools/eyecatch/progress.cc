#include "tools/eyecatch/progress.h"

#include <unistd.h>

#include <cstdio>

namespace eyecatch::tools {

Progress::Progress(std::string label)
    : label_(std::move(label)), tty_(::isatty(2) != 0), start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::Update(double done, double total, const char* unit) {
  const auto now = std::chrono::steady_clock::now();
  if (first_done_ < 0) first_done_ = done, start_ = now;
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.1 : 5.0) && done < total) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? (done - first_done_) / elapsed : 0.0;
  const double left = rate > 0 ? (total - done) / rate : 0.0;
  const int width = 30, filled = total > 0 ? static_cast<int>(width * std::min(1.0, done / total)) : 0;
  std::string bar(filled, '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "%s%s [%s] %g/%g %s, %.3g %s/s, %.0f s left%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), done, total, unit, rate, unit, left, tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::Finish() {
  if (drawn_ && tty_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

void Progress::Step(const std::string& what) {
  Finish();
  std::fprintf(stderr, "%s: %s\n", label_.c_str(), what.c_str());
  std::fflush(stderr);
}

}  // namespace eyecatch::tools
