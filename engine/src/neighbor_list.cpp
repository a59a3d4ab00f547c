#include "neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <new>

#include "silodem/engine/cell_grid.h"
#include "headroom.h"

namespace silodem {

void NeighborList::build(const CacheLineVector<Vec3>& from, const EngineParticles& p, double skin,
                         int threads, const SpringSeeds* seeds) {
  const int n = static_cast<int>(p.size());
  offsets.assign(n + 1, 0);
  if (n == 0) {
    partner.clear(); shear.clear(); buildPos.clear(); ++builds;
    return;
  }
  double rmax = 0;
  for (int i = 0; i < n; ++i) rmax = std::max(rmax, p.radius[i]);
  const CellGrid g = makeGrid(from, 2 * rmax + skin);
  const int ncell = g.cells();

  // Counting sort of particles into cells: cellIndex_ lists particles cell by cell, in index
  // order within a cell, so the build is deterministic.
  cellOf_.resize(n);
  cellStart_.assign(ncell + 1, 0);
  for (int i = 0; i < n; ++i) { cellOf_[i] = g.index(from[i]); ++cellStart_[cellOf_[i] + 1]; }
  for (int c = 0; c < ncell; ++c) cellStart_[c + 1] += cellStart_[c];
  cellIndex_.resize(n);
  fill_.assign(cellStart_.begin(), cellStart_.end() - 1);
  for (int i = 0; i < n; ++i) cellIndex_[fill_[cellOf_[i]]++] = i;

  // Calls emit(j) for each partner of particle i (j > i within the cutoff), in the order the
  // cells give them. (Without a branch, each cell's candidates written out and the slot taken
  // for a partner, a build at 101,182 grains was slower: a list-build stage of 51 us a step
  // against 42.5.)
  auto visit = [&](int i, auto&& emit) {
    const Vec3 ri = from[i];
    const int c = cellOf_[i];
    const int ix = c % g.nx, iy = (c / g.nx) % g.ny, iz = c / (g.nx * g.ny);
    const bool iImm = p.immobile[i] != 0;
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = iz + dz;
      if (z < 0 || z >= g.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = iy + dy;
        if (y < 0 || y >= g.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = ix + dx;
          if (x < 0 || x >= g.nx) continue;
          const int cc = (z * g.ny + y) * g.nx + x;
          for (int k = cellStart_[cc]; k < cellStart_[cc + 1]; ++k) {
            const int j = cellIndex_[k];
            if (j <= i || (iImm && p.immobile[j] && !listImmobilePairs)) continue;
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (norm2(ri - from[j]) < cut * cut) emit(j);
          }
        }
      }
    }
  };

  // One pass over the candidates: each thread lists the rows of its share of the particles
  // (contiguous, in order), the first in `partner` itself and the others in buffers of their
  // own, which are then put after it. The count-then-fill of two passes searched every cell
  // twice: at 101,182 grains a build took 113 ms, against 63 ms.
  const int teams = std::max(1, threads);
  // The buffers of threads this build does not have are given back (a team that dropped to
  // one thread keeps none).
  rows_.resize(static_cast<size_t>(teams));
  auto share = [n, teams](int t) { return static_cast<int>(static_cast<int64_t>(n) * t / teams); };
  partner.clear();
  // An allocation that fails inside the threads is thrown again after them.
  bool outOfMemory = false;
#pragma omp parallel for schedule(static, 1) num_threads(teams) if (teams > 1)
  for (int t = 0; t < teams; ++t) {
    std::vector<int32_t>& row = t == 0 ? partner : rows_[t];
    if (t > 0) row.clear();
    try {
      for (int i = share(t); i < share(t + 1); ++i) {
        const size_t first = row.size();
        visit(i, [&row](int j) { row.push_back(j); });
        // Sorted partners make the entry order independent of cell geometry, so lists built
        // from slightly different positions enumerate a pair at the same rank.
        std::sort(row.begin() + static_cast<std::ptrdiff_t>(first), row.end());
        offsets[i + 1] = static_cast<int>(row.size() - first);
      }
      if (t > 0) trimToHeadroom(row);  // each buffer keeps room for its count and a sixteenth
    } catch (const std::bad_alloc&) {
#pragma omp atomic write
      outOfMemory = true;
    }
  }
  if (outOfMemory) throw std::bad_alloc();
  for (int i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  const int total = offsets[n];
  resizeWithHeadroom(partner, total);
  trimToHeadroom(partner);
  if (keepShear) {
    resizeWithHeadroom(shear, total);
    std::fill(shear.begin(), shear.end(), Vec3{});
  }
  const bool carry = keepShear && seeds && static_cast<int>(seeds->offsets.size()) == n + 1;

#pragma omp parallel for schedule(static, 1) num_threads(teams) if (teams > 1)
  for (int t = 0; t < teams; ++t) {
    if (t > 0) std::copy(rows_[t].begin(), rows_[t].end(), partner.begin() + offsets[share(t)]);
    if (!carry) continue;
    for (int i = share(t); i < share(t + 1); ++i) {
      // Both runs are sorted: a merge finds the persisting pairs.
      int o = seeds->offsets[i];
      const int oEnd = seeds->offsets[i + 1];
      for (int k = offsets[i]; k < offsets[i + 1] && o < oEnd; ++k) {
        while (o < oEnd && seeds->partner[o] < partner[k]) ++o;
        if (o < oEnd && seeds->partner[o] == partner[k]) shear[k] = seeds->shear[o];
      }
    }
  }
  if (&from != &buildPos) buildPos = from;
  ++builds;
}

void NeighborList::renumberedRows(const std::vector<int32_t>* newIndex, int nNew, bool liveOnly,
                                  std::vector<int32_t>& toOffsets, std::vector<int32_t>& toPartner,
                                  std::vector<Vec3>& toShear) const {
  const int n = offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1;
  const bool springs = keepShear && shear.size() == partner.size();
  auto map = [&](int i) { return newIndex ? (*newIndex)[i] : i; };
  // A spring that holds something: a zero spring and a fresh entry are the same (+0 each).
  auto live = [&](int e) {
    if (!springs) return false;
    const Vec3& s = shear[e];
    return s.x != 0 || s.y != 0 || s.z != 0;
  };
  auto kept = [&](int e) { return !liveOnly || live(e); };
  toOffsets.assign(nNew + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int e = offsets[i]; e < offsets[i + 1]; ++e)
      if (kept(e)) ++toOffsets[std::min(map(i), map(partner[e])) + 1];
  for (int i = 0; i < nNew; ++i) toOffsets[i + 1] += toOffsets[i];
  toPartner.resize(toOffsets[nNew]);
  toShear.resize(springs ? toOffsets[nNew] : 0);
  std::vector<int32_t> fill(toOffsets.begin(), toOffsets.end() - 1);
  for (int i = 0; i < n; ++i)
    for (int e = offsets[i]; e < offsets[i + 1]; ++e) {
      if (!kept(e)) continue;
      const int a = map(i), b = map(partner[e]);
      const int lo = std::min(a, b), q = fill[lo]++;
      toPartner[q] = std::max(a, b);
      // The spring is the displacement of the entry's owner against its partner: a pair whose
      // owner changes under the new numbering sees it from the other side.
      if (springs) toShear[q] = !live(e) ? Vec3{} : a < b ? shear[e] : -shear[e];
    }
  // Each row sorted by partner, as a build sorts it.
  std::vector<std::pair<int32_t, Vec3>> run;
  for (int i = 0; i < nNew; ++i) {
    const int b = toOffsets[i], e = toOffsets[i + 1];
    // After a small move most rows are still in order.
    if (e - b < 2 || std::is_sorted(toPartner.begin() + b, toPartner.begin() + e)) continue;
    run.clear();
    for (int q = b; q < e; ++q) run.push_back({toPartner[q], springs ? toShear[q] : Vec3{}});
    std::sort(run.begin(), run.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (int q = b; q < e; ++q) {
      toPartner[q] = run[q - b].first;
      if (springs) toShear[q] = run[q - b].second;
    }
  }
}

void NeighborList::seedsRenumbered(const std::vector<int32_t>* newIndex, int nNew, SpringSeeds& out) const {
  out.partner.clear();
  out.shear.clear();
  if (!keepShear || shear.size() != partner.size()) { out.offsets.clear(); return; }
  renumberedRows(newIndex, nNew, true, out.offsets, out.partner, out.shear);
}

void NeighborList::renumber(const std::vector<int32_t>& newIndex) {
  std::vector<int32_t> o, q;
  std::vector<Vec3> sh;
  renumberedRows(&newIndex, static_cast<int>(newIndex.size()), false, o, q, sh);
  // The mapped rows are the list: taken as they are, not copied (the old storage goes with
  // the temporaries; the next build adds its headroom).
  offsets.swap(o);
  partner.swap(q);
  if (keepShear) shear.swap(sh);
}

int NeighborList::find(int i, int j) const {
  if (i < 0 || i + 1 >= static_cast<int>(offsets.size())) return -1;
  const auto b = partner.begin() + offsets[i], e = partner.begin() + offsets[i + 1];
  const auto it = std::lower_bound(b, e, j);
  return it != e && *it == j ? static_cast<int>(it - partner.begin()) : -1;
}

size_t NeighborList::bytes() const {
  size_t rows = 0;
  for (const auto& r : rows_) rows += r.capacity() * 4;
  return rows + offsets.capacity() * 4 + partner.capacity() * 4 + shear.capacity() * sizeof(Vec3) +
         buildPos.capacity() * sizeof(Vec3) + (cellStart_.capacity() + cellIndex_.capacity() +
                                                cellOf_.capacity() + fill_.capacity()) * 4;
}

}  // namespace silodem
