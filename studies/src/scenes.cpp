#include "silodem/studies/scenes.h"

#include <cmath>
#include <vector>

namespace silodem::studies {

int addRoughBase(Simulation& sim, const BaseSpec& spec, std::mt19937_64& rng) {
  const double a = 0.5 * spec.diameter;
  const double rMax = spec.radius - a;
  if (rMax <= 0 || spec.height < spec.diameter) return 0;
  std::uniform_real_distribution<double> u(-rMax, rMax), uz(a, spec.height - a);
  // Grid of already placed centres, so each trial checks only nearby grains.
  const double cell = spec.diameter;
  const int nc = static_cast<int>(std::ceil(2 * rMax / cell)) + 1;
  std::vector<std::vector<Vec3>> grid(static_cast<size_t>(nc) * nc);
  auto cellOf = [&](double v) { return std::min(nc - 1, std::max(0, static_cast<int>((v + rMax) / cell))); };
  const double area = M_PI * rMax * rMax;
  const int target = static_cast<int>(area * (spec.height - spec.diameter + 1e-9) / (M_PI / 6 * spec.diameter * spec.diameter * spec.diameter) * 0.9) + 1;
  int placed = 0, misses = 0;
  const int maxMisses = spec.attemptsPerGrain * 20;
  while (placed < target && misses < maxMisses) {
    Vec3 c{u(rng), u(rng), uz(rng)};
    if (c.x * c.x + c.y * c.y > rMax * rMax) continue;
    const int cx = cellOf(c.x), cy = cellOf(c.y);
    bool ok = true;
    for (int dx = -1; dx <= 1 && ok; ++dx)
      for (int dy = -1; dy <= 1 && ok; ++dy) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= nc || y >= nc) continue;
        for (const Vec3& q : grid[static_cast<size_t>(y) * nc + x])
          if (norm2(q - c) < spec.diameter * spec.diameter) { ok = false; break; }
      }
    if (!ok) { ++misses; continue; }
    grid[static_cast<size_t>(cy) * nc + cx].push_back(c);
    const double m = 1.0 * std::pow(spec.diameter, 3);
    sim.addParticle(c, a, m, true);
    ++placed;
    misses = 0;
  }
  return placed;
}

double addLatticeColumn(Simulation& sim, double radius, double zBottom, int count, double spacing,
                        std::mt19937_64& rng, double diameter) {
  const double a = 0.5 * diameter;
  const double jitter = 0.5 * (spacing - diameter);
  std::uniform_real_distribution<double> uj(-jitter, jitter), uv(-0.1, 0.1);
  const double rMax = radius - a - jitter;
  const int half = static_cast<int>(std::floor(rMax / spacing));
  std::vector<Vec3> layer;
  for (int ix = -half; ix <= half; ++ix)
    for (int iy = -half; iy <= half; ++iy) {
      const double x = ix * spacing, y = iy * spacing;
      if (x * x + y * y <= rMax * rMax) layer.push_back({x, y, 0});
    }
  if (layer.empty()) layer.push_back({0, 0, 0});
  double top = zBottom;
  const double m = std::pow(diameter, 3);
  for (int k = 0; k < count; ++k) {
    const Vec3 base = layer[k % layer.size()];
    const double z = zBottom + (k / static_cast<int>(layer.size())) * spacing;
    const Vec3 c{base.x + uj(rng), base.y + uj(rng), z + uj(rng)};
    sim.addParticle(c, a, m, false, {uv(rng), uv(rng), uv(rng)});
    top = std::max(top, c.z);
  }
  return top;
}

Simulation baseAndColumn(const SceneConfig& config, int count, uint64_t seed, double zBottom, double spacing,
                         const EngineAids& aids) {
  Simulation sim(config, aids);
  std::mt19937_64 rng(seed);
  BaseSpec b;
  b.radius = config.cylinderRadius;
  addRoughBase(sim, b, rng);
  addLatticeColumn(sim, config.cylinderRadius, zBottom, count, spacing, rng);
  return sim;
}

double kineticEnergyPerParticle(const Simulation& sim) {
  const Observables o = sim.observe();
  if (o.mobileCount == 0) return 0;
  return (o.kineticTranslational + o.kineticRotational) / static_cast<double>(o.mobileCount);
}

bool settle(Simulation& sim, double threshold, double maxTime, int64_t checkEvery, NumericalError* error) {
  const double tEnd = sim.time() + maxTime;
  while (sim.time() < tEnd) {
    if (!sim.step(checkEvery, error)) return false;
    if (kineticEnergyPerParticle(sim) <= threshold) return true;
  }
  return false;
}

}  // namespace silodem::studies
