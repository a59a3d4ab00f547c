#pragma once
// One-way waits between the threads of a step: each thread raises its flag to the step it has
// finished a stage of, and a thread that needs that stage of some others waits for their flags
// alone. Where a full barrier would hold every thread until the slowest arrives, a thread that
// needs nobody's result goes straight on.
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
  // taken off its core gives the core back instead of spinning through a time slice.
  static constexpr int kSpinsBeforeYield = 1 << 14;

  // Room for `threads` flags, all lowered. Call outside the threads' region: its start makes
  // the lowered flags visible to all of them.
  void reset(int threads) {
    flags_.reserve(threads, 1);
    for (int t = 0; t < threads; ++t) *flags_.region(t) = 0;
  }
  size_t bytes() const { return flags_.bytes(); }
  // Thread t has finished `step`: what it wrote before is visible to whoever sees the flag.
  void raise(int t, int64_t step) { __atomic_store_n(flags_.region(t), step, __ATOMIC_RELEASE); }
  // Returns once threads [0, t) have all raised their flags to `step` or beyond; what they
  // wrote before raising is then visible to the caller.
  void waitForEarlier(int t, int64_t step) const {
    for (int q = 0; q < t; ++q) {
      int spins = 0;
      while (__atomic_load_n(flags_.region(q), __ATOMIC_ACQUIRE) < step) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        if (++spins == kSpinsBeforeYield) {
          spins = 0;
          sched_yield();
        }
      }
    }
  }

 private:
  ThreadPages<int64_t> flags_;
};

}  // namespace silodem
