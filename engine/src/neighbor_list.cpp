#include "neighbor_list.h"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace silodem {

namespace {

struct CellGrid {
  double x0, y0, z0, inv;
  int nx, ny, nz;
  int index(Vec3 r) const {
    int ix = std::clamp(static_cast<int>((r.x - x0) * inv), 0, nx - 1);
    int iy = std::clamp(static_cast<int>((r.y - y0) * inv), 0, ny - 1);
    int iz = std::clamp(static_cast<int>((r.z - z0) * inv), 0, nz - 1);
    return (iz * ny + iy) * nx + ix;
  }
};

// Cells at least as wide as the largest cutoff; widened if the particles spread so far apart
// (a run going wrong) that the grid would dwarf the particle count.
CellGrid makeGrid(const std::vector<Vec3>& r, double cell, size_t n) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& q : r) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  const double maxCells = 8.0 * static_cast<double>(n) + 1000.0;
  for (;;) {
    double ex = (hi.x - lo.x) / cell + 1, ey = (hi.y - lo.y) / cell + 1, ez = (hi.z - lo.z) / cell + 1;
    if (ex * ey * ez <= maxCells) {
      return {lo.x, lo.y, lo.z, 1.0 / cell, static_cast<int>(ex), static_cast<int>(ey),
              static_cast<int>(ez)};
    }
    cell *= 1.5;
  }
}

}  // namespace

double NeighborList::maxDisplacement2(const ParticleArrays& p) const {
  double m = 0;
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    if (p.immobile[i]) continue;
    m = std::max(m, norm2(p.pos[i] - buildPos[i]));
  }
  return m;
}

void NeighborList::build(const std::vector<Vec3>& from, const ParticleArrays& p, double skin,
                         int threads) {
  const int n = static_cast<int>(p.size());
  // Keep the previous list to carry springs across the rebuild.
  oldOffsets_.swap(offsets);
  oldPartner_.swap(partner);
  if (keepShear) oldShear_.swap(shear);
  const int nOld = oldOffsets_.empty() ? 0 : static_cast<int>(oldOffsets_.size()) - 1;

  offsets.assign(n + 1, 0);
  if (n == 0) {
    partner.clear(); shear.clear(); revOffsets.assign(1, 0); revEntries.clear();
    buildPos.clear(); ++builds;
    return;
  }
  double rmax = 0;
  for (int i = 0; i < n; ++i) rmax = std::max(rmax, p.radius[i]);
  const CellGrid g = makeGrid(from, 2 * rmax + skin, n);
  const int ncell = g.nx * g.ny * g.nz;

  // Counting sort of particles into cells: cellIndex_ lists particles cell by cell, in index
  // order within a cell, so the build is deterministic.
  cellOf_.resize(n);
  cellStart_.assign(ncell + 1, 0);
  for (int i = 0; i < n; ++i) { cellOf_[i] = g.index(from[i]); ++cellStart_[cellOf_[i] + 1]; }
  for (int c = 0; c < ncell; ++c) cellStart_[c + 1] += cellStart_[c];
  cellIndex_.resize(n);
  {
    std::vector<int32_t>& fill = count_;
    fill.assign(cellStart_.begin(), cellStart_.end() - 1);
    for (int i = 0; i < n; ++i) cellIndex_[fill[cellOf_[i]]++] = i;
  }

  // Two passes over the same candidate loop: count, then fill at the prefix-summed offsets.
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

#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    int cnt = 0;
    visit(i, [&](int) { ++cnt; });
    offsets[i + 1] = cnt;
  }
  for (int i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  const int total = offsets[n];
  partner.resize(total);
  if (keepShear) shear.assign(total, Vec3{});

#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    int e = offsets[i];
    visit(i, [&](int j) { partner[e++] = j; });
    // Sorting each particle's partners makes the entry order independent of cell geometry,
    // so lists built from slightly different positions enumerate a pair at the same rank.
    std::sort(partner.begin() + offsets[i], partner.begin() + offsets[i + 1]);
    if (keepShear && i < nOld) {
      // Carry springs: both partner runs are sorted, so a merge finds persisting pairs.
      int o = oldOffsets_[i];
      const int oEnd = oldOffsets_[i + 1];
      for (int k = offsets[i]; k < offsets[i + 1] && o < oEnd; ++k) {
        while (o < oEnd && oldPartner_[o] < partner[k]) ++o;
        if (o < oEnd && oldPartner_[o] == partner[k]) shear[k] = oldShear_[o];
      }
    }
  }

  // Reverse index: for each particle, the entries in which it is the partner, in entry order.
  revOffsets.assign(n + 1, 0);
  for (int e = 0; e < total; ++e) ++revOffsets[partner[e] + 1];
  for (int i = 0; i < n; ++i) revOffsets[i + 1] += revOffsets[i];
  revEntries.resize(total);
  count_.assign(revOffsets.begin(), revOffsets.end() - 1);
  for (int e = 0; e < total; ++e) revEntries[count_[partner[e]]++] = e;

  if (&from != &buildPos) buildPos = from;
  ++builds;
}

}  // namespace silodem
