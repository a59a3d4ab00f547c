#include "spatial_order.h"

#include "silodem/engine/cell_grid.h"

namespace silodem {

std::vector<int32_t> spatialOrder(const CacheLineVector<Vec3>& pos, const CacheLineVector<uint8_t>& immobile,
                                  double cellSize) {
  const int n = static_cast<int>(pos.size());
  std::vector<int32_t> perm(n);
  if (n == 0) return perm;
  const CellGrid g = makeGrid(pos, cellSize);
  const int ncell = g.cells();
  // Counting sort on key = cell, offset by the number of cells for immobile grains.
  std::vector<int32_t> key(n), start(2 * static_cast<size_t>(ncell) + 1, 0);
  for (int i = 0; i < n; ++i) {
    key[i] = g.index(pos[i]) + (immobile[i] ? ncell : 0);
    ++start[key[i] + 1];
  }
  for (size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  for (int i = 0; i < n; ++i) perm[start[key[i]]++] = i;
  return perm;
}

}  // namespace silodem
