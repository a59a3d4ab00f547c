#pragma once
// A uniform grid of cubic cells over a set of points: the neighbour list searches it, and the
// spatial order numbers particles cell by cell with it.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "silodem/engine/vec3.h"

namespace silodem {

struct CellGrid {
  double x0, y0, z0, inv;
  int nx, ny, nz;
  int cells() const { return nx * ny * nz; }
  int index(Vec3 r) const {
    int ix = std::clamp(static_cast<int>((r.x - x0) * inv), 0, nx - 1);
    int iy = std::clamp(static_cast<int>((r.y - y0) * inv), 0, ny - 1);
    int iz = std::clamp(static_cast<int>((r.z - z0) * inv), 0, nz - 1);
    return (iz * ny + iy) * nx + ix;
  }
};

// Cells at least `cell` wide; widened if the points spread so far apart (a run going wrong)
// that the grid would dwarf the point count. `r`: any vector of Vec3.
template <class Points>
inline CellGrid makeGrid(const Points& r, double cell) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& q : r) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  const double maxCells = 8.0 * static_cast<double>(r.size()) + 1000.0;
  for (;;) {
    double ex = (hi.x - lo.x) / cell + 1, ey = (hi.y - lo.y) / cell + 1, ez = (hi.z - lo.z) / cell + 1;
    if (ex * ey * ez <= maxCells)
      return {lo.x, lo.y, lo.z, 1.0 / cell, static_cast<int>(ex), static_cast<int>(ey), static_cast<int>(ez)};
    cell *= 1.5;
  }
}

}  // namespace silodem
