#pragma once
// Verlet neighbour list over a cell list, as flat arrays (offsets + partners) with each pair's
// tangential spring stored beside its entry. Half list: a pair appears once, under the lower
// index, and each particle's partners are sorted; pairs of two immobile particles are never
// listed.
#include <cstdint>
#include <vector>

#include "silodem/engine/particles.h"

namespace silodem {

// Springs to carry into a new list, in the numbering of the new list: for each particle i, the
// partners j > i it had a spring with (sorted) and the springs.
struct SpringSeeds {
  std::vector<int32_t> offsets;  // n + 1, or empty: no springs
  std::vector<int32_t> partner;
  std::vector<Vec3> shear;
};

struct NeighborList {
  std::vector<int32_t> offsets;  // n + 1
  std::vector<int32_t> partner;  // j of each entry
  std::vector<Vec3> shear;       // elastic tangential displacement per entry (friction only)
  CacheLineVector<Vec3> buildPos;  // positions the list was built from
  bool keepShear = true;
  bool listImmobilePairs = false;  // benchmark aid: pairs of two immobile grains never interact
  int64_t builds = 0;

  size_t entries() const { return partner.size(); }

  // Rebuilds from `from` (usually the current positions) with cutoff a_i + a_j + skin. The
  // springs in `seeds` are put on their pairs' entries (those of pairs no longer listed drop).
  void build(const CacheLineVector<Vec3>& from, const EngineParticles& p, double skin, int threads,
             const SpringSeeds* seeds = nullptr);

  // The list's springs, renumbered by newIndex (old index -> new index; null: unchanged), as
  // seeds for a list of n particles.
  void seedsRenumbered(const std::vector<int32_t>* newIndex, int n, SpringSeeds& out) const;

  // The same pairs and springs under another numbering (old index -> new index): the list a
  // build from the same positions in that numbering gives, without the search (buildPos is the
  // caller's to renumber). Tested against such a build in tests/test_neighbor.cpp.
  void renumber(const std::vector<int32_t>& newIndex);

  // Entry of pair (i, j), i < j, or -1.
  int find(int i, int j) const;

  size_t bytes() const;

 private:
  // The rows under another numbering (null: the same), each pair under its lower new index, its
  // spring seen from that side, rows sorted by partner; `liveOnly`: only pairs whose spring
  // holds something.
  void renumberedRows(const std::vector<int32_t>* newIndex, int nNew, bool liveOnly, std::vector<int32_t>& toOffsets,
                      std::vector<int32_t>& toPartner, std::vector<Vec3>& toShear) const;
  // scratch, kept between builds so a rebuild allocates nothing once sizes settle
  std::vector<int32_t> cellStart_, cellIndex_, cellOf_, fill_;
  std::vector<std::vector<int32_t>> rows_;  // per thread of a build: the partners of its rows
};

}  // namespace silodem
