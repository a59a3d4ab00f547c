#pragma once
// Lines that another core wrote last, fetched a few at a time while other work runs. Fetched
// in one burst they would hold up the loads that follow them (a core keeps only so many misses
// in flight); spread out, each arrives while the work in between runs from the cache.
#include <cstdint>

namespace silodem {

class SpreadPrefetch {
 public:
  static constexpr int kMaxRanges = 6;
  // Adds the lines of [begin, end) to the plan; `write`: fetched to be written.
  void add(const void* begin, const void* end, bool write) {
    const auto b = reinterpret_cast<uintptr_t>(begin) & ~uintptr_t{63}, e = reinterpret_cast<uintptr_t>(end);
    if (b >= e || count_ == kMaxRanges) return;
    ranges_[count_++] = {b, e, write};
    lines_ += (e - b + 63) / 64;
  }
  int64_t lines() const { return lines_; }
  // Issues the next `n` lines of the plan, in order; nothing once the plan is done.
  void issue(int64_t n) {
    while (n > 0 && at_ < count_) {
      Range& r = ranges_[at_];
      for (; n > 0 && r.next < r.end; --n, r.next += 64) {
        if (r.write) __builtin_prefetch(reinterpret_cast<const void*>(r.next), 1, 3);
        else __builtin_prefetch(reinterpret_cast<const void*>(r.next), 0, 3);
      }
      if (r.next >= r.end) ++at_;
    }
  }

 private:
  struct Range { uintptr_t next, end; bool write; };
  Range ranges_[kMaxRanges] = {};
  int count_ = 0, at_ = 0;
  int64_t lines_ = 0;
};

}  // namespace silodem
