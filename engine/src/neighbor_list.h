#pragma once
// Verlet neighbour list over a cell list, as flat arrays (offsets + partners) with each pair's
// tangential spring stored beside its entry. Half list: a pair appears once, under the lower
// index; pairs of two immobile particles are never listed. A reverse index (for each particle,
// the entries where it is the partner) lets forces be gathered without atomics and in an
// order that does not depend on the thread count.
#include <cstdint>
#include <vector>

#include "silodem/engine/particles.h"

namespace silodem {

struct NeighborList {
  std::vector<int32_t> offsets;  // n + 1
  std::vector<int32_t> partner;  // j of each entry
  std::vector<Vec3> shear;       // elastic tangential displacement per entry (friction only)
  std::vector<int32_t> revOffsets, revEntries;
  std::vector<Vec3> buildPos;    // positions the list was built from
  bool keepShear = true;
  bool listImmobilePairs = false;  // benchmark aid: pairs of two immobile grains never interact
  int64_t builds = 0;

  size_t entries() const { return partner.size(); }

  // Rebuilds from `from` (usually the current positions) with cutoff a_i + a_j + skin.
  // Springs of pairs present before and after are carried over.
  void build(const std::vector<Vec3>& from, const ParticleArrays& p, double skin, int threads);

  // Largest squared displacement of any mobile particle since the last build.
  double maxDisplacement2(const ParticleArrays& p) const;

 private:
  // scratch, kept between builds so a rebuild allocates nothing once sizes settle
  std::vector<int32_t> cellStart_, cellIndex_, cellOf_, count_;
  std::vector<int32_t> oldOffsets_, oldPartner_;
  std::vector<Vec3> oldShear_;
};

}  // namespace silodem
