#pragma once
// One-way waits between the threads of a step: each thread raises its flag to the step it has
// finished a stage of, and a thread that needs that stage of some others waits for their flags
// alone. Where a full barrier would hold every thread until the slowest arrives, a thread that
// needs nobody's result goes straight on. All of them raised and awaited make the barrier.
// The flags live on pages of their own (thread_pages.h): the waiting thread reads the line the
// flag's owner writes, and nothing else may share it.
#include <cstddef>
#include <cstdint>
#include <sched.h>

#include "thread_pages.h"

namespace silodem {

class StepFlags {
 public:
  // Spins before each yield of the processor: a thread waiting for one that the scheduler has
  // taken off its core gives the core back instead of spinning through a time slice. With more
  // threads than the process may run at once, the one waited for is often off its core: then
  // the waiter yields almost at once (libgomp likewise cuts its spinning when oversubscribed;
  // 4 threads on 2 cores took 2 to 5 times longer with the long spin).
  static constexpr int kSpinsBeforeYield = 1 << 14;
  static constexpr int kSpinsWhenOversubscribed = 64;
  static int spinsFor(int threads) {
    static const int cores = [] {
      cpu_set_t set;
      return sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
    }();
    return threads > cores ? kSpinsWhenOversubscribed : kSpinsBeforeYield;
  }

  // Room for `threads` flags, all lowered, and the spins before a yield for that team. Call
  // outside the threads' region: its start makes the lowered flags visible to all of them.
  void reset(int threads) {
    flags_.reserve(threads, 1);
    for (int t = 0; t < threads; ++t) *flags_.region(t) = 0;
    spins_ = spinsFor(threads);
  }
  size_t bytes() const { return flags_.bytes(); }
  // Thread t has finished `step`: what it wrote before is visible to whoever sees the flag.
  void raise(int t, int64_t step) { __atomic_store_n(flags_.region(t), step, __ATOMIC_RELEASE); }
  // Returns once threads [0, t) have all raised their flags to `step` or beyond; what they
  // wrote before raising is then visible to the caller.
  void waitForEarlier(int t, int64_t step) const { waitFor(0, t, step); }
  // Returns once threads [0, threads) have all raised their flags to `step` or beyond. Each
  // thread raising its flag to its n-th barrier and then waiting for all makes a barrier of
  // the team that costs one line from each other thread. libgomp's barrier also makes a system
  // call at each (to wake threads that may sleep): on the 2-core VM, two threads passed 1.34 us
  // a barrier against 0.28 us for these flags.
  void waitForAll(int threads, int64_t step) const { waitFor(0, threads, step); }

 private:
  void waitFor(int first, int last, int64_t step) const {
    for (int q = first; q < last; ++q) {
      int spins = 0;
      while (__atomic_load_n(flags_.region(q), __ATOMIC_ACQUIRE) < step) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        if (++spins == spins_) {
          spins = 0;
          sched_yield();
        }
      }
    }
  }

  ThreadPages<int64_t> flags_;
  int spins_ = kSpinsBeforeYield;
};

}  // namespace silodem
