// The threads' scratch on pages of their own (engine/src/thread_pages.h) and the one-way waits
// between threads (engine/src/step_flags.h). That the step gives the same bits on 1 to 4
// threads with them is tested on trajectories in test_threads.cpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <thread>
#include <vector>

#include "silodem/engine/vec3.h"
#include "step_flags.h"
#include "thread_pages.h"

using silodem::StepFlags;
using silodem::ThreadPages;
using silodem::Vec3;

namespace {

uintptr_t address(const void* p) { return reinterpret_cast<uintptr_t>(p); }

TEST(ThreadPages, EachRegionStartsOnAPageAndTakesWholePages) {
  ThreadPages<Vec3> pages;
  pages.reserve(3, 1000);  // 24,000 B a region: six pages
  ASSERT_EQ(pages.threads(), 3);
  EXPECT_GE(pages.elements(), 1000u);
  EXPECT_EQ(pages.bytes(), 3u * 6 * 4096);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(address(pages.region(t)) % 4096, 0u) << "region " << t;
    if (t > 0) EXPECT_EQ(address(pages.region(t)) - address(pages.region(t - 1)), 6u * 4096);
  }
}

TEST(ThreadPages, GrowingClearsAndNotGrowingKeeps) {
  ThreadPages<double> pages;
  pages.reserve(2, 3);
  for (int t = 0; t < 2; ++t)
    for (size_t k = 0; k < pages.elements(); ++k) EXPECT_EQ(pages.region(t)[k], 0.0);
  pages.region(1)[2] = 7.5;
  pages.reserve(1, 2);  // fits: nothing changes
  EXPECT_EQ(pages.threads(), 2);
  EXPECT_EQ(pages.region(1)[2], 7.5);
  pages.reserve(4, 3);  // more threads: new pages, all cleared
  EXPECT_EQ(pages.threads(), 4);
  EXPECT_EQ(pages.region(1)[2], 0.0);
  EXPECT_EQ(address(pages.region(3)) % 4096, 0u);
}

TEST(StepFlags, TheFirstThreadWaitsForNoOne) {
  StepFlags flags;
  flags.reset(2);
  flags.waitForEarlier(0, 1000);  // returns at once, or the test hangs
  flags.raise(0, 5);
  flags.waitForEarlier(1, 5);
  flags.waitForEarlier(1, 3);  // a flag raised beyond the step also lets a waiter on
  SUCCEED();
}

// Three threads in the pattern of the step: each writes its value of a step, raises its flag,
// and reads the earlier threads' values once their flags are up. A waiter that went on early
// would read a value of an earlier step.
TEST(StepFlags, AWaiterSeesWhatTheEarlierThreadsWroteBeforeRaising) {
  constexpr int kThreads = 3, kSteps = 20000;
  StepFlags flags;
  flags.reset(kThreads);
  // One value per thread and step parity, each on a line of its own.
  struct alignas(64) Slot { int64_t v = 0; };
  std::vector<Slot> value(2 * kThreads);
  std::vector<int64_t> wrong(kThreads, 0);
  std::vector<std::thread> team;
  for (int t = 0; t < kThreads; ++t)
    team.emplace_back([&, t] {
      for (int64_t step = 1; step <= kSteps; ++step) {
        // The first thread the slowest, so that the others do wait for it.
        for (volatile int spin = 0; spin < (t == 0 ? 400 : 0); spin = spin + 1) {
        }
        value[2 * t + step % 2].v = step;
        flags.raise(t, step);
        flags.waitForEarlier(t, step);
        for (int q = 0; q < t; ++q) {
          // Thread q waits for no later thread, so it may be steps ahead: its slot of this
          // parity then holds a later step of the same parity, never an earlier one.
          const int64_t seen = value[2 * q + step % 2].v;
          if (seen < step || (seen - step) % 2 != 0) ++wrong[t];
        }
      }
    });
  for (std::thread& th : team) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
}

}  // namespace
