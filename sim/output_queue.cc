#include "sim/output_queue.h"

#include <chrono>

#include "core/check.h"

namespace eyecatch::sim {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

OutputQueue::OutputQueue(int capacity) : capacity_(capacity) {
  EYECATCH_CHECK(capacity >= 0, "output queue capacity");
  if (capacity_ > 0) thread_ = std::thread([this] { Run(); });
}

OutputQueue::~OutputQueue() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    tasks_.clear();
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void OutputQueue::Run() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || !tasks_.empty(); });
    if (tasks_.empty()) return;  // stopped
    std::function<void()> task = std::move(tasks_.front());
    tasks_.pop_front();
    running_task_ = true;
    lock.unlock();
    changed_.notify_all();  // a place in the queue is free
    const auto t0 = Clock::now();
    std::exception_ptr failure;
    try {
      task();
    } catch (...) {
      failure = std::current_exception();
    }
    task = nullptr;  // the frames it holds go now, not at the next task
    const double s = Since(t0);
    lock.lock();
    busy_s_ += s;
    running_task_ = false;
    if (failure && !failure_) {
      failure_ = failure;
      tasks_.clear();  // nothing after a failed write runs, as in a single-threaded run
    }
    changed_.notify_all();
  }
}

void OutputQueue::RethrowFailure() {
  if (failure_) std::rethrow_exception(failure_);
}

void OutputQueue::Push(std::function<void()> task) {
  if (capacity_ == 0) {
    const auto t0 = Clock::now();
    task();
    busy_s_ += Since(t0);
    return;
  }
  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  EYECATCH_CHECK(!stop_, "Push after Finish");
  changed_.wait(lock, [this] { return failure_ || static_cast<int>(tasks_.size()) < capacity_; });
  blocked_s_ += Since(t0);
  RethrowFailure();
  tasks_.push_back(std::move(task));
  lock.unlock();
  changed_.notify_all();
}

void OutputQueue::Finish() {
  if (capacity_ == 0) return;
  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  changed_.wait(lock, [this] { return failure_ || (tasks_.empty() && !running_task_); });
  stop_ = true;
  lock.unlock();
  changed_.notify_all();
  thread_.join();
  blocked_s_ += Since(t0);
  RethrowFailure();
}

int OutputQueue::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int>(tasks_.size()) + (running_task_ ? 1 : 0);
}

double OutputQueue::busy_s() const {
  std::lock_guard<std::mutex> lock(mu_);
  return busy_s_;
}

}  // namespace eyecatch::sim
