#pragma once
// Grains much faster than the rest of a packing at rest (a rattler, a grain rolling on the
// free surface). The near entries (near_list.h) are built again once any grain has moved half
// the second skin, so a handful of such grains would decide alone how often every entry is
// built, and how wide the skin must be. A grain that moved more than kShare of that allowance
// since the last near build is made hot at the next: all its list pairs become near entries,
// whatever their distance, so its own moves can no longer leave a touching pair out. Its
// moves are then checked at every step against the list's skin instead (as the list's own
// checks would, simulation.cpp), and the near builds wait for the others.
//
// No result depends on which grains are hot, only the speed: a near set holds every pair that
// can touch before the next build either way (near_list.h). The choice is made per block from
// positions alone, so it is the same on every thread count.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "silodem/engine/cache_line_vector.h"

#include "silodem/engine/vec3.h"

namespace silodem {

struct HotGrains {
  // Hot: moved more than this share of the allowed move (half the second skin) since the last
  // near build. The builds then come at least 1 / kShare times less often, as long as the
  // grains go on as they went.
  static constexpr double kShare = 0.5;
  // At most a block's mobile grains over this are hot (and at least one), the fastest: a hot
  // grain's pairs cost a near entry each, touching or not, and when a whole block moves its
  // entries are better built often than made the whole list.
  static constexpr int kMaxShareDivisor = 64;

  CacheLineVector<uint8_t> flag;  // per particle: 1 while hot
  CacheLineVector<Vec3> at;       // per particle, while hot: its position at the near build
  std::vector<int32_t> list;      // block b's hot grains: [start[b], start[b] + count[b])
  std::vector<int32_t> count;  // per block

  // Sized, and nothing hot: the numbering or the list changed (hot grains are chosen anew
  // from the moves between two near builds of the same list).
  void reset(size_t particles, int blocks) {
    flag.assign(particles, 0);
    at.resize(particles);
    list.resize(particles);
    count.assign(blocks, 0);
  }

  // At a near build, before any block is built (the builds read the partners' flags): the
  // hot grains of block b, the mobile grains [b0, b1). `builtAt` holds the positions at the
  // last near build (NaN for a grain that was hot, whose own is `at`). With `valid` false
  // the last build's positions are of no use: nothing is hot.
  void choose(int b, int b0, int b1, const Vec3* pos, const Vec3* builtAt, double allowed2, bool valid) {
    const int cap = std::max(1, (b1 - b0) / kMaxShareDivisor);
    const double threshold2 = kShare * kShare * allowed2;
    // The candidates with their moves, each computed once, so that the ranking below compares
    // fixed values. Per thread: the blocks are chosen on the threads that own them.
    thread_local std::vector<std::pair<double, int32_t>> candidates;
    candidates.clear();
    if (valid)
      for (int i = b0; i < b1; ++i) {
        const double m2 = norm2(pos[i] - (flag[i] ? at[i] : builtAt[i]));
        if (m2 > threshold2) candidates.push_back({m2, i});
      }
    if (static_cast<int>(candidates.size()) > cap) {
      // The fastest, ties to the lower index: the same choice on every run.
      std::nth_element(candidates.begin(), candidates.begin() + cap, candidates.end(),
                       [](const auto& x, const auto& y) {
                         return x.first > y.first || (x.first == y.first && x.second < y.second);
                       });
      candidates.resize(cap);
    }
    const int n = static_cast<int>(candidates.size());
    for (int k = 0; k < n; ++k) list[b0 + k] = candidates[k].second;
    std::sort(list.begin() + b0, list.begin() + b0 + n);
    std::memset(flag.data() + b0, 0, static_cast<size_t>(std::max(0, b1 - b0)));
    for (int k = b0; k < b0 + n; ++k) flag[list[k]] = 1;
    count[b] = n;
  }

  // The largest squared move of block b's hot grains since `since` (the list build).
  double maxMove2(int b, int b0, const Vec3* pos, const Vec3* since) const {
    double m = 0;
    for (int k = b0, e = b0 + count[b]; k < e; ++k) m = std::max(m, norm2(pos[list[k]] - since[list[k]]));
    return m;
  }

  // What a hot grain's near-build position is set to: a grain's move against it is NaN, which
  // the step's largest move (std::max(largest, move)) passes over.
  static Vec3 notChecked() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan};
  }

  size_t bytes() const {
    return flag.capacity() + at.capacity() * sizeof(Vec3) + list.capacity() * 4 + count.capacity() * 4;
  }
};

}  // namespace silodem
