#include "silodem/studies/pour.h"

#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"

namespace silodem::studies {

namespace {

using Clock = std::chrono::steady_clock;

// Tries to place `count` grains in the insertion region without overlapping anything there.
int insertBatch(Simulation& sim, int count, double rMax, double zLo, double zHi, double speed,
                std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(-rMax, rMax), uz(zLo, zHi);
  // Only grains near the region can be in the way: collect them once per batch.
  std::vector<Vec3> near;
  const ParticleArrays& p = sim.particles();
  for (size_t i = 0; i < p.size(); ++i)
    if (p.pos[i].z > zLo - 1.0) near.push_back(p.pos[i]);
  int placed = 0;
  for (int k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Vec3 c{ux(rng), ux(rng), uz(rng)};
      if (c.x * c.x + c.y * c.y > rMax * rMax) continue;
      bool free = true;
      for (const Vec3& q : near)
        if (norm2(q - c) < 1.0) { free = false; break; }
      if (!free) continue;
      sim.addParticle(c, 0.5, 1.0, false, {0, 0, -speed});
      near.push_back(c);
      ++placed;
      break;
    }
  }
  return placed;
}

[[noreturn]] void numericalFailure(const NumericalError& e, const char* phase) {
  throw NumericalFailure(std::string(phase) + ": " + e.message());
}

}  // namespace

PourResult pourPacking(const StudyConfig& cfg, const RunControl& control) {
  const PackingConfig& pc = cfg.packing;
  Simulation sim(sceneFor(cfg));
  sim.setMaxOverlapAllowed(cfg.model.max_overlap);
  std::mt19937_64 rng(pc.seed);
  BaseSpec base;
  base.radius = pc.radius;
  base.height = pc.base_height;
  PourResult res;
  res.baseGrains = addRoughBase(sim, base, rng);
  const auto t0 = Clock::now();
  auto lastReport = t0;
  int64_t particleSteps = 0;
  auto report = [&](const char* phase, double simTime, double fraction) {
    if (!control.progress) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - lastReport).count() < control.progressInterval) return;
    lastReport = now;
    const double s = std::chrono::duration<double>(now - t0).count();
    Progress pr{phase, simTime, 0, fraction, particleSteps / std::max(s, 1e-9),
                fraction > 0 ? s * (1 - fraction) / fraction : -1};
    control.progress(pr);
  };

  // A steady pour: the rate scales with the cross-section so grains fall the same few d at
  // any R. The region sits insert_gap above the free surface estimated from the grains
  // already in (phi ~ 0.6), so it rises with the pile.
  const double rate = pc.pour_rate * (pc.radius / 5.0) * (pc.radius / 5.0);
  const double batchTime = 0.1;
  const int64_t batchSteps = std::max<int64_t>(1, std::llround(batchTime / cfg.model.dt));
  const double rMax = pc.radius - 1.0;
  const double grainVolume = M_PI / 6.0;
  double owed = 0;
  int inserted = 0;
  NumericalError err;
  while (inserted < pc.n) {
    owed += rate * batchTime;
    const int want = std::min(pc.n - inserted, static_cast<int>(owed));
    if (want > 0) {
      const double surface = pc.base_height + inserted * grainVolume / (0.6 * M_PI * pc.radius * pc.radius);
      const double zLo = surface + pc.insert_gap;
      const int got = insertBatch(sim, want, rMax, zLo, zLo + pc.insert_height, pc.release_speed, rng);
      inserted += got;
      owed -= got;
    }
    if (!sim.step(batchSteps, &err)) numericalFailure(err, "pour");
    particleSteps += batchSteps * static_cast<int64_t>(sim.particles().size());
    report("pour", sim.time(), static_cast<double>(inserted) / pc.n);
  }
  res.pourTime = sim.time();

  const int64_t chunk = std::max<int64_t>(1, std::llround(0.2 / cfg.model.dt));
  const double settleStart = sim.time();
  for (;;) {
    res.kineticEnergy = kineticEnergyPerParticle(sim);
    if (res.kineticEnergy <= pc.settle_threshold) break;
    if (sim.time() - settleStart > pc.settle_max_time) {
      std::ostringstream m;
      m << "the packing did not settle: kinetic energy per grain " << res.kineticEnergy << " mgd after "
        << pc.settle_max_time << " tau (packing.settle_threshold = " << pc.settle_threshold
        << "); raise packing.settle_max_time or packing.settle_threshold";
      throw StudyError(m.str());
    }
    if (!sim.step(chunk, &err)) numericalFailure(err, "settle");
    particleSteps += chunk * static_cast<int64_t>(sim.particles().size());
    report("settle", sim.time() - settleStart, (sim.time() - settleStart) / pc.settle_max_time);
  }
  res.settleTime = sim.time() - settleStart;
  res.state = sim.saveState();
  // Every run starts its clock at the packing: t = 0, no wall program.
  res.state.time = 0;
  res.state.programStart = 0;
  res.state.program = WallProgram();
  res.particleSteps = particleSteps;
  res.wallSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace silodem::studies
