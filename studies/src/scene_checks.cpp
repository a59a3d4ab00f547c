#include "silodem/studies/scene_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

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
  // Pairs through a cell grid of the largest diameter: linear in N for any packing. Positions
  // that are not finite cannot be placed in a cell and are reported as an infinite overlap.
  double rmax = 0;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (int64_t i = 0; i < n; ++i) {
    const Vec3 r = p.pos[i];
    if (!std::isfinite(r.x + r.y + r.z)) {
      consider(std::numeric_limits<double>::infinity(), ContactKind::Pair, i, -1);
      return w;
    }
    rmax = std::max(rmax, p.radius[i]);
    lo = {std::min(lo.x, r.x), std::min(lo.y, r.y), std::min(lo.z, r.z)};
    hi = {std::max(hi.x, r.x), std::max(hi.y, r.y), std::max(hi.z, r.z)};
  }
  double cell = std::max(2 * rmax, 1e-12);
  auto extent = [&](double a, double b) { return static_cast<int64_t>((b - a) / cell) + 1; };
  // A scattered scene would need a huge grid: widen the cells until it is a few per grain.
  while (static_cast<double>(extent(lo.x, hi.x)) * extent(lo.y, hi.y) * extent(lo.z, hi.z) > 8.0 * n + 1000)
    cell *= 1.5;
  const int64_t nx = extent(lo.x, hi.x), ny = extent(lo.y, hi.y), nz = extent(lo.z, hi.z);
  auto cellOf = [&](Vec3 r) {
    const int64_t ix = std::min(nx - 1, static_cast<int64_t>((r.x - lo.x) / cell));
    const int64_t iy = std::min(ny - 1, static_cast<int64_t>((r.y - lo.y) / cell));
    const int64_t iz = std::min(nz - 1, static_cast<int64_t>((r.z - lo.z) / cell));
    return (iz * ny + iy) * nx + ix;
  };
  std::vector<int64_t> start(static_cast<size_t>(nx * ny * nz) + 1, 0), order(n), of(n);
  for (int64_t i = 0; i < n; ++i) { of[i] = cellOf(p.pos[i]); ++start[of[i] + 1]; }
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int64_t> fill(start.begin(), start.end() - 1);
    for (int64_t i = 0; i < n; ++i) order[fill[of[i]]++] = i;
  }
  for (int64_t i = 0; i < n; ++i) {
    const int64_t c = of[i];
    const int64_t ix = c % nx, iy = (c / nx) % ny, iz = c / (nx * ny);
    for (int64_t z = std::max<int64_t>(0, iz - 1); z <= std::min(nz - 1, iz + 1); ++z)
      for (int64_t y = std::max<int64_t>(0, iy - 1); y <= std::min(ny - 1, iy + 1); ++y)
        for (int64_t x = std::max<int64_t>(0, ix - 1); x <= std::min(nx - 1, ix + 1); ++x) {
          const int64_t cc = (z * ny + y) * nx + x;
          for (int64_t k = start[cc]; k < start[cc + 1]; ++k) {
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
