#pragma once
// The entries of the Verlet list whose pairs are within a small second skin, rebuilt from the
// list whenever a grain moved half that skin. The pair stage walks only these: in a packing
// at rest more than half the list's pairs are a skin apart and never touch, and testing them
// every step, an unpredictable branch each, cost more than the touching pairs' forces.
//
// The near entries of a particle are a subsequence of its list entries, in list order, stored
// in the particle's own slots of the list (so each thread builds those of its own particles).
// A pair that is not near cannot touch before the next near build, so the step would only
// clear its spring and cross slot, every step: the build clears them once. The forces, their
// sums and their order are therefore those of the full list, bit for bit.
#include <cstdint>
#include <vector>

#include "silodem/engine/vec3.h"

namespace silodem {

struct NearEntry {
  int32_t entry;    // index in the Verlet list (its spring, its cross slot)
  int32_t partner;  // the list's partner of that entry, kept beside it to save a dependent load
};

struct NearList {
  std::vector<NearEntry> slots;        // sized as the Verlet list; particle i uses [off[i], end[i])
  std::vector<int32_t> localEnd, end;  // per particle: end of its in-block entries, of all
  std::vector<Vec3> builtAt;           // positions at the near build
  bool dirty = true;                   // the Verlet list changed: build before the next forces

  void resize(size_t entries, size_t particles) {
    slots.resize(entries);
    localEnd.resize(particles);
    end.resize(particles);
    builtAt.resize(particles);
    dirty = true;
  }
  size_t bytes() const {
    return slots.capacity() * sizeof(NearEntry) + (localEnd.capacity() + end.capacity()) * 4 +
           builtAt.capacity() * sizeof(Vec3);
  }
};

}  // namespace silodem
