#include "bench_packing.h"

#include <chrono>
#include <filesystem>
#include <random>

#include <nlohmann/json.hpp>

#include "silodem/studies/scenes.h"
#include "silodem/studies/state_file.h"

namespace silodem::app {


SceneConfig benchConfig(double radius, const std::string& variant) {
  SceneConfig c;
  c.cylinderRadius = radius;
  if (variant == "frictionless") { c.contact.mu = 0; c.contact.mu_wall = 0; }
  return c;
}

Packing buildPacking(int n, double radius, const std::string& variant, const std::string& cacheDir) {
  std::string path;
  if (!cacheDir.empty()) {
    std::filesystem::create_directories(cacheDir);
    path = cacheDir + "/bench-" + variant + "-" + std::to_string(n) + "-" + std::to_string(static_cast<int>(radius)) + ".state";
    if (std::filesystem::exists(path)) {
      nlohmann::json header;
      EngineState st = studies::loadStateFile(path, header);
      return {radius, std::move(st), benchConfig(radius, variant)};
    }
  }
  // Each variant settles its own packing: a frictional one slumps once friction is removed,
  // and would be timed on a tenth of the contacts.
  SceneConfig c = benchConfig(radius, variant);
  c.threads = 2;
  Simulation sim(c);
  std::mt19937_64 rng(2024);
  studies::BaseSpec b;
  b.radius = radius;
  studies::addRoughBase(sim, b, rng);
  studies::addLatticeColumn(sim, radius, 2.8, n, 1.05, rng);
  studies::settle(sim, 1e-4, 30.0, 2000);
  sim.setThreads(1);
  Packing pk{radius, sim.saveState(), benchConfig(radius, variant)};
  if (!path.empty()) studies::saveStateFile(path, pk.state, {{"kind", "bench packing"}, {"n", n}, {"radius", radius}});
  return pk;
}


Timing timeSteps(const Packing& pk, int threads, int steps, const EngineAids::ExtraWork& extra, bool fixedTeam) {
  SceneConfig c = pk.config;
  c.threads = threads;
  EngineAids aids;
  aids.extraWork = extra;
  Simulation sim(c, aids);
  sim.loadState(pk.state);
  sim.setAdaptiveThreads(!fixedTeam);
  sim.step(200);  // warm caches and the thread pool
  const int64_t r0 = sim.rebuildCount();
  sim.setStageTiming(true);
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StageTimings stages = sim.stageTimings();
  const double n = static_cast<double>(sim.particles().size());
  int64_t contacts = 0;
  for (const ContactRecord& r : sim.contacts()) contacts += r.kind == ContactKind::Pair;
  return {threads, s, n * steps / s, sim.rebuildCount() - r0,
          static_cast<double>(sim.neighborEntries()) / n, static_cast<double>(sim.nearEntries()) / n,
          static_cast<double>(contacts) / n, stages, sim.threadStageTimings(),
          sim.memoryBytes(), sim.activeThreads()};
}

}  // namespace silodem::app
