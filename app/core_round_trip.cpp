#include "core_round_trip.h"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace silodem::app {

namespace {

using Clock = std::chrono::steady_clock;

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// The processors this process may run on (its affinity, which a container or taskset narrows).
int usableCpus() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return static_cast<int>(std::thread::hardware_concurrency());
  return CPU_COUNT(&set);
}

// One measurement, or 0 when the two threads had to share a core (a wait that needed the
// scheduler) or the round ran past its time: the number would then be the scheduler's.
double oneRound(int passes) {
  // The counter on a line of its own: nothing else may travel with it.
  struct alignas(128) Line { std::atomic<int> v{0}; };
  Line line;
  std::atomic<bool> spoilt{false};
  const auto deadline = Clock::now() + std::chrono::milliseconds(500);
  // Waits for the counter to reach `want`; false when the round is spoilt.
  auto waitFor = [&](int want) {
    for (int spins = 0; line.v.load(std::memory_order_acquire) != want; ++spins) {
      if (spoilt.load(std::memory_order_relaxed)) return false;
      relax();
      if (spins == 1 << 22) {
        // Tens of milliseconds: the other thread is not running, and the round would time the
        // scheduler, not the cores.
        spoilt.store(true, std::memory_order_relaxed);
        return false;
      }
    }
    return true;
  };
  std::thread other([&] {
    for (int k = 0; k < passes; ++k) {
      if (!waitFor(2 * k + 1)) return;
      line.v.store(2 * k + 2, std::memory_order_release);
    }
  });
  // Both threads running before the clock starts.
  line.v.store(1, std::memory_order_release);
  bool ok = waitFor(2);
  const auto t0 = Clock::now();
  for (int k = 1; ok && k < passes; ++k) {
    line.v.store(2 * k + 1, std::memory_order_release);
    ok = waitFor(2 * k + 2);
    // The clock now and then only: reading it costs about as much as a round trip.
    if (ok && k % 1024 == 0 && Clock::now() > deadline) ok = false;
  }
  const auto t1 = Clock::now();
  spoilt.store(spoilt.load() || !ok);
  other.join();
  if (spoilt.load()) return 0;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / (passes - 1);
}

}  // namespace

double coreRoundTripNs(int rounds, int passes) {
  if (usableCpus() < 2 || rounds < 1 || passes < 2) return 0;
  // The median of the rounds that were not spoilt.
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r)
    if (const double ns = oneRound(passes); ns > 0) t.push_back(ns);
  if (t.empty()) return 0;
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace silodem::app
