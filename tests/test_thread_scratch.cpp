// The threads' scratch on pages of their own (engine/src/thread_pages.h), the per-grain arrays on
// cache lines (cache_line_vector.h), and the one-way waits
// between threads and the barrier made of them (engine/src/step_flags.h). That the step gives
// the same bits on 1 to 4 threads with them is tested on trajectories in test_threads.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "silodem/engine/cache_line_vector.h"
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

// A barrier for the test's threads (std::barrier is C++20), spinning and yielding.
class TestBarrier {
 public:
  explicit TestBarrier(int n) : n_(n) {}
  void wait() {
    const int gen = gen_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
      count_.store(0, std::memory_order_relaxed);
      gen_.store(gen + 1, std::memory_order_release);
    } else {
      while (gen_.load(std::memory_order_acquire) == gen) std::this_thread::yield();
    }
  }

 private:
  const int n_;
  std::atomic<int> count_{0}, gen_{0};
};

// Three threads in the pattern of the step: each writes its value of a step into the slot of
// the step's parity, raises its flag, reads the earlier threads' values once their flags are
// up, and meets the others at a barrier. A waiter that went on early would read an earlier
// step's value; two slots would not do if a thread could get two steps ahead.
TEST(StepFlags, AWaiterSeesWhatTheEarlierThreadsWroteBeforeRaising) {
  constexpr int kThreads = 3, kSteps = 5000;
  StepFlags flags;
  flags.reset(kThreads);
  TestBarrier barrier(kThreads);
  // One value per thread and step parity, each on a line of its own. The flags order them;
  // the values are atomics only so that the reads are not a data race by the language's rules.
  struct alignas(64) Slot { std::atomic<int64_t> v{0}; };
  std::vector<Slot> value(2 * kThreads);
  std::vector<int64_t> wrong(kThreads, 0);
  std::vector<std::thread> team;
  for (int t = 0; t < kThreads; ++t)
    team.emplace_back([&, t] {
      for (int64_t step = 1; step <= kSteps; ++step) {
        // The first thread the slowest, so that the others do wait for it.
        for (volatile int spin = 0; spin < (t == 0 ? 400 : 0); spin = spin + 1) {
        }
        value[2 * t + step % 2].v.store(step, std::memory_order_relaxed);
        flags.raise(t, step);
        flags.waitForEarlier(t, step);
        for (int q = 0; q < t; ++q)
          if (value[2 * q + step % 2].v.load(std::memory_order_relaxed) != step) ++wrong[t];
        barrier.wait();
      }
    });
  for (std::thread& th : team) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
}

// The flags as the step's barrier (raise, then wait for all): each thread, a different one
// the slowest in turn, writes its value of a round, meets the others, reads every other
// thread's value of that round, and meets them again before the next round overwrites it. A
// thread let through before the slowest had raised would read the last round's value. Then
// the flags are lowered and a smaller team does the same: flags left up by the first team
// would let the second through at once.
TEST(StepFlags, RaisedByAllTheyAreABarrier) {
  StepFlags flags;
  struct alignas(64) Slot { std::atomic<int64_t> v{0}; };
  for (const int threads : {3, 2}) {
    SCOPED_TRACE(threads);
    constexpr int kRounds = 2000;
    flags.reset(threads);
    std::vector<Slot> value(threads);
    std::vector<int64_t> wrong(threads, 0);
    std::vector<std::thread> team;
    for (int t = 0; t < threads; ++t)
      team.emplace_back([&, t] {
        int64_t barriers = 0;
        for (int64_t round = 1; round <= kRounds; ++round) {
          for (volatile int spin = 0; spin < (round % threads == t ? 400 : 0); spin = spin + 1) {
          }
          value[t].v.store(round, std::memory_order_relaxed);
          flags.raise(t, ++barriers);
          flags.waitForAll(threads, barriers);
          for (int q = 0; q < threads; ++q)
            if (value[q].v.load(std::memory_order_relaxed) != round) ++wrong[t];
          flags.raise(t, ++barriers);
          flags.waitForAll(threads, barriers);
        }
      });
    for (std::thread& th : team) th.join();
    for (int t = 0; t < threads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
  }
}

}  // namespace

// Every allocation starts on a line, also after growing, so a block start that is a whole
// number of lines from the array's start begins a line.
TEST(CacheLineVector, StartsOnALine) {
  silodem::CacheLineVector<Vec3> v;
  silodem::CacheLineVector<uint8_t> u;
  for (size_t n : {1u, 3u, 100u, 5000u, 100000u}) {
    v.resize(n);
    u.resize(n);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(v.data()) % silodem::kCacheLine, 0u) << n;
    EXPECT_EQ(reinterpret_cast<uintptr_t>(u.data()) % silodem::kCacheLine, 0u) << n;
  }
  v.shrink_to_fit();
  EXPECT_EQ(reinterpret_cast<uintptr_t>(v.data()) % silodem::kCacheLine, 0u);
}

// Any element can be made to begin a line, contents and capacity kept; a vector so placed
// keeps that element on a line when it is copied inside a LineStart scope.
TEST(CacheLineVector, AnyElementCanBeginALine) {
  for (size_t k : {0u, 1u, 5u, 1538u, 2999u}) {
    silodem::CacheLineVector<Vec3> v(3077);
    silodem::CacheLineVector<int32_t> w(3077);
    silodem::CacheLineVector<uint8_t> u(3077);
    for (size_t i = 0; i < v.size(); ++i) {
      v[i] = {double(i), 0, 1};
      w[i] = static_cast<int32_t>(i);
      u[i] = static_cast<uint8_t>(i);
    }
    v.reserve(4000);
    silodem::putOnLine(v, k);
    silodem::putOnLine(w, k);
    silodem::putOnLine(u, k);
    EXPECT_TRUE(silodem::beginsLine(v, k)) << k;
    EXPECT_TRUE(silodem::beginsLine(w, k)) << k;
    EXPECT_TRUE(silodem::beginsLine(u, k)) << k;
    EXPECT_EQ(v.size(), 3077u);
    EXPECT_GE(v.capacity(), 4000u);
    for (size_t i = 0; i < v.size(); ++i) {
      ASSERT_EQ(v[i].x, double(i));
      ASSERT_EQ(w[i], static_cast<int32_t>(i));
      ASSERT_EQ(u[i], static_cast<uint8_t>(i));
    }
  }
}
