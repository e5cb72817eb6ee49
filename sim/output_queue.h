#pragma once
// A writer thread for a trial's outputs: tasks (render the third-person view, encode a PNG or EXR,
// label a frame, write a file) run one at a time, in the order they were pushed, on a thread of their
// own, so the loop waits for an encoder or the disk only when `capacity` tasks are already queued.
// The bound is what keeps memory bounded: each queued task holds copies of its frame.
//
// Failure: the first task that throws stops the queue; the tasks after it never run (as when a
// single-threaded run stops at its first failed write), and its exception is rethrown on the caller's
// thread by the next Push() or by Finish(). Files are written by the tasks themselves, atomically
// (sim/atomic_file.h, render/image_io.h), so a stopped queue leaves nothing half-written.
// Capacity 0: no thread, Push() runs the task at once (the single-threaded path, kept for comparisons).

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace eyecatch::sim {

class OutputQueue {
 public:
  explicit OutputQueue(int capacity);
  // Without Finish() (the caller is unwinding): drops the queued tasks and waits for the running one.
  ~OutputQueue();
  OutputQueue(const OutputQueue&) = delete;
  OutputQueue& operator=(const OutputQueue&) = delete;

  // Blocks while `capacity` tasks are queued; rethrows a failed task's exception.
  void Push(std::function<void()> task);
  // Waits until every task has run; rethrows a failed task's exception. Push() after it is a bug.
  void Finish();

  int queued() const;
  // Seconds the caller was blocked in Push() and Finish(), and seconds the tasks ran.
  double blocked_s() const { return blocked_s_; }
  double busy_s() const;

 private:
  void Run();
  void RethrowFailure();

  const int capacity_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> tasks_;
  bool running_task_ = false, stop_ = false;
  std::exception_ptr failure_;
  double blocked_s_ = 0.0, busy_s_ = 0.0;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace eyecatch::sim
