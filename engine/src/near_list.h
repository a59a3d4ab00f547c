#pragma once
// The entries of the Verlet list whose pairs are within a small second skin, rebuilt from the
// list whenever a grain moved half that skin. The pair stage walks only these: in a packing
// at rest more than half the list's pairs are a skin apart and never touch, and testing them
// every step, an unpredictable branch each, cost more than the touching pairs' forces.
//
// The near entries of a block's particles are a subsequence of their list entries, in list
// order, stored from the block's first slot of the list on, one particle after the other (so
// each thread builds those of its own blocks, and a block's near entries are contiguous).
// A pair that is not near cannot touch before the next near build, so the step would only
// clear its spring and cross slot, every step: the build clears them once. The forces, their
// sums and their order are therefore those of the full list, bit for bit.
#include <cstdint>
#include <vector>

#include "headroom.h"
#include "silodem/engine/cache_line_vector.h"
#include "silodem/engine/vec3.h"

namespace silodem {

struct NearEntry {
  int32_t entry;    // index in the Verlet list (its spring, its cross slot)
  int32_t owner;    // the particle whose entry it is
  int32_t partner;  // the list's partner of that entry, kept beside it to save a dependent load
};

struct NearList {
  // Sized as the Verlet list. Particle i of a block starting at b0 uses [begin, end[i]), begin
  // being end[i - 1], or the list's off[b0] for the block's first particle.
  CacheLineVector<NearEntry> slots;
  // With friction, each near entry's tangential spring, beside the entry: the step reads and
  // writes the springs in one stream, not scattered through the list's (NeighborList::shear),
  // which the near build fills them from and which they are written back to at each near build
  // and at the end of each run of steps, so that outside the steps the list's springs are the
  // springs.
  CacheLineVector<Vec3> springs;
  CacheLineVector<int32_t> end;     // per particle: end of its entries
  CacheLineVector<Vec3> builtAt;    // positions at the near build
  bool dirty = true;                // the Verlet list changed: build before the next forces

  void resize(size_t entries, size_t particles, bool withSprings) {
    resizeWithHeadroom(slots, entries);
    resizeWithHeadroom(springs, withSprings ? entries : 0);
    end.resize(particles);
    builtAt.resize(particles);
    dirty = true;
  }
  size_t bytes() const {
    return slots.capacity() * sizeof(NearEntry) + springs.capacity() * sizeof(Vec3) +
           end.capacity() * 4 + builtAt.capacity() * sizeof(Vec3);
  }
};

}  // namespace silodem
