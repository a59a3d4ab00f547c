#include "core_round_trip.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace silodem::app {

namespace {

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

double oneRound(int passes) {
  // The counter on a line of its own: nothing else may travel with it.
  struct alignas(128) Line { std::atomic<int> v{0}; };
  Line line;
  std::thread other([&] {
    for (int k = 0; k < passes; ++k) {
      while (line.v.load(std::memory_order_acquire) != 2 * k + 1) relax();
      line.v.store(2 * k + 2, std::memory_order_release);
    }
  });
  // Both threads running before the clock starts.
  line.v.store(1, std::memory_order_release);
  while (line.v.load(std::memory_order_acquire) != 2) relax();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; k < passes; ++k) {
    line.v.store(2 * k + 1, std::memory_order_release);
    while (line.v.load(std::memory_order_acquire) != 2 * k + 2) relax();
  }
  const auto t1 = std::chrono::steady_clock::now();
  other.join();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / (passes - 1);
}

}  // namespace

double coreRoundTripNs(int rounds, int passes) {
  if (std::thread::hardware_concurrency() < 2 || rounds < 1 || passes < 2) return 0;
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) t.push_back(oneRound(passes));
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace silodem::app
