#pragma once
// The fixed decomposition of the pair-force stage that makes the force sums independent of the
// thread count. Particles (in spatial order) are cut into kBlocks blocks of equal count, the
// same for every thread count; threads take whole blocks. Within a block a pair's force goes
// straight to both grains (Newton's third law); a pair whose partner lies in a later block
// writes its force to a slot of the cross buffer instead, and the partner gathers its slots in
// slot order once the earlier blocks are done. Every grain therefore sums the same terms in the same
// order whichever thread computed them.
#include <cstdint>
#include <vector>

#include "neighbor_list.h"
#include "silodem/engine/cache_line_vector.h"
#include "silodem/engine/vec3.h"

namespace silodem {

struct ForceBlocks {
  // 12 = lcm(1, 2, 3, 4): one to four threads get equal shares.
#ifndef SILODEM_FORCE_BLOCKS
#define SILODEM_FORCE_BLOCKS 12
#endif
  static constexpr int kBlocks = SILODEM_FORCE_BLOCKS;
  int32_t blockStart[kBlocks + 1] = {};
  std::vector<int32_t> crossBegin;  // per particle: first entry whose partner lies in a later block
  std::vector<int32_t> crossSlot;   // n + 1: slot of particle i's first cross entry
  std::vector<int32_t> revOffsets, revSlots;  // per particle: the slots where it is the partner
  CacheLineVector<Vec3> crossF, crossT;          // per slot: force on the list owner, n x F_t

  void build(const NeighborList& list, int n, bool torques);
  // Particles [first, last) of thread t among `threads`.
  void range(int t, int threads, int& first, int& last) const {
    first = blockStart[t * kBlocks / threads];
    last = blockStart[(t + 1) * kBlocks / threads];
  }
  size_t bytes() const;
};

}  // namespace silodem
