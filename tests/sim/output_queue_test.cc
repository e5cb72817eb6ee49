// OutputQueue: tasks run in order on one thread, the queue never holds more than its capacity, and the
// first failure stops it, reaching the caller from Push() or Finish() with the later tasks not run.

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sim/output_queue.h"

namespace eyecatch::sim {
namespace {

TEST(OutputQueue, RunsTasksInOrderOnAnotherThread) {
  std::vector<int> order;
  std::thread::id ran_on;
  OutputQueue queue(3);
  for (int i = 0; i < 50; ++i) {
    queue.Push([&order, &ran_on, i] {
      order.push_back(i);  // one writer thread: no lock needed
      ran_on = std::this_thread::get_id();
    });
  }
  queue.Finish();
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[i], i);
  EXPECT_NE(ran_on, std::this_thread::get_id());
}

TEST(OutputQueue, HoldsAtMostItsCapacity) {
  constexpr int kCapacity = 2;
  std::atomic<int> pushed{0}, started{0};
  std::atomic<bool> release{false};
  OutputQueue queue(kCapacity);
  std::thread producer([&] {
    for (int i = 0; i < 6; ++i) {
      queue.Push([&] {
        ++started;
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      });
      ++pushed;
    }
  });
  // The first task runs (and blocks), two more wait in the queue: the fourth Push must block.
  while (started == 0 || pushed < 1 + kCapacity) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(pushed, 1 + kCapacity);
  EXPECT_EQ(queue.queued(), 1 + kCapacity);
  release = true;
  producer.join();
  queue.Finish();
  EXPECT_EQ(started, 6);
  EXPECT_GT(queue.blocked_s(), 0.0);
}

TEST(OutputQueue, FirstFailureStopsTheQueueAndReachesTheCaller) {
  std::atomic<int> ran{0};
  OutputQueue queue(4);
  queue.Push([&] { ++ran; });
  queue.Push([] { throw std::runtime_error("disk full: a.png"); });
  bool thrown = false;
  try {
    // The failure arrives at some Push or at Finish; the tasks after it never run.
    for (int i = 0; i < 100; ++i) {
      queue.Push([&] { ran += 1000; });
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    queue.Finish();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_STREQ(e.what(), "disk full: a.png");
  }
  EXPECT_TRUE(thrown);
  EXPECT_EQ(ran, 1);
}

TEST(OutputQueue, CapacityZeroRunsEachTaskAtOnce) {
  const std::thread::id caller = std::this_thread::get_id();
  int ran = 0;
  OutputQueue queue(0);
  queue.Push([&] {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    ++ran;
  });
  EXPECT_EQ(ran, 1);
  EXPECT_THROW(queue.Push([] { throw std::runtime_error("x"); }), std::runtime_error);
  queue.Finish();
}

TEST(OutputQueue, DestroyedUnfinishedDropsWhatWaits) {
  std::atomic<int> ran{0};
  std::atomic<bool> started{false}, release{false};
  std::thread releaser;
  {
    OutputQueue queue(8);
    queue.Push([&] {
      started = true;
      while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ++ran;
    });
    for (int i = 0; i < 5; ++i) queue.Push([&] { ran += 100; });
    while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    releaser = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      release = true;
    });
    // The caller unwinds (an error of its own): the running task ends, the waiting ones never start.
  }
  releaser.join();
  EXPECT_EQ(ran, 1);
}

}  // namespace
}  // namespace eyecatch::sim
