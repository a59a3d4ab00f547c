#include "silodem/studies/scene_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "silodem/engine/cell_grid.h"

namespace silodem::studies {

std::string WorstOverlap::describe() const {
  std::ostringstream s;
  s.precision(6);
  if (index < 0) return "no overlap";
  if (!std::isfinite(overlap)) {
    s << "particle " << id << " has a non-finite position";
    return s.str();
  }
  switch (kind) {
    case ContactKind::Pair:
      s << "particles " << id << " and " << partnerId << " overlap by " << overlap << " d";
      break;
    case ContactKind::SideWall: s << "particle " << id << " overlaps the side wall by " << overlap << " d"; break;
    case ContactKind::Floor: s << "particle " << id << " overlaps the floor by " << overlap << " d"; break;
  }
  return s.str();
}

WorstOverlap worstOverlap(const ParticleArrays& p, const SceneConfig& scene) {
  WorstOverlap w;
  const int64_t n = static_cast<int64_t>(p.size());
  if (n == 0) return w;
  auto consider = [&](double delta, ContactKind kind, int64_t i, int64_t j) {
    if (delta > w.overlap) {
      w.overlap = delta;
      w.kind = kind;
      w.index = i;
      w.partnerIndex = j;
      w.id = p.id[i];
      w.partnerId = j >= 0 ? p.id[j] : -1;
    }
  };
  // Walls first, so a pair found later with the same overlap does not hide behind them.
  for (int64_t i = 0; i < n; ++i) {
    if (p.immobile[i]) continue;
    const Vec3 r = p.pos[i];
    if (scene.cylinderRadius > 0)
      consider(std::hypot(r.x, r.y) + p.radius[i] - scene.cylinderRadius, ContactKind::SideWall, i, -1);
    if (scene.hasFloor) consider(p.radius[i] - (r.z - scene.floorZ), ContactKind::Floor, i, -1);
  }
  // Pairs through the engine's cell grid, cells of the largest diameter: linear in N for any
  // packing. Positions that are not finite cannot be placed in a cell and are reported as an
  // infinite overlap.
  double rmax = 0;
  for (int64_t i = 0; i < n; ++i) {
    const Vec3 r = p.pos[i];
    if (!std::isfinite(r.x + r.y + r.z)) {
      consider(std::numeric_limits<double>::infinity(), ContactKind::Pair, i, -1);
      return w;
    }
    rmax = std::max(rmax, p.radius[i]);
  }
  const CellGrid grid = makeGrid(p.pos, std::max(2 * rmax, 1e-12));
  std::vector<int> start(static_cast<size_t>(grid.cells()) + 1, 0), of(n);
  std::vector<int64_t> order(n);
  for (int64_t i = 0; i < n; ++i) { of[i] = grid.index(p.pos[i]); ++start[of[i] + 1]; }
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int64_t i = 0; i < n; ++i) order[fill[of[i]]++] = i;
  }
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  for (int64_t i = 0; i < n; ++i) {
    const int c = of[i];
    const int ix = c % nx, iy = (c / nx) % ny, iz = c / (nx * ny);
    for (int z = std::max(0, iz - 1); z <= std::min(nz - 1, iz + 1); ++z)
      for (int y = std::max(0, iy - 1); y <= std::min(ny - 1, iy + 1); ++y)
        for (int x = std::max(0, ix - 1); x <= std::min(nx - 1, ix + 1); ++x) {
          const int cc = (z * ny + y) * nx + x;
          for (int k = start[cc]; k < start[cc + 1]; ++k) {
            const int64_t j = order[k];
            if (j <= i || (p.immobile[i] && p.immobile[j])) continue;
            consider(p.radius[i] + p.radius[j] - norm(p.pos[i] - p.pos[j]), ContactKind::Pair, i, j);
          }
        }
  }
  return w;
}

namespace {
std::string overlapMessage(const WorstOverlap& w, double tolerance) {
  std::ostringstream s;
  s << "the scene starts with overlapping grains: " << w.describe() << " (tolerance " << tolerance
    << " d); a start must be free of overlaps: the stored spring energy 1/2 k_n delta^2 would "
       "launch the grains. Re-make the packing, or insert grains further apart";
  return s.str();
}
}  // namespace

OverlapError::OverlapError(const WorstOverlap& w, double tol)
    : StudyError(overlapMessage(w, tol)), worst(w), tolerance(tol) {}

void requireNoOverlap(const ParticleArrays& particles, const SceneConfig& scene, double tolerance) {
  const WorstOverlap w = worstOverlap(particles, scene);
  if (w.overlap > tolerance) throw OverlapError(w, tolerance);
}

}  // namespace silodem::studies
