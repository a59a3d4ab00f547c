// `silodem bench --savings`: what the engine saves by modelling only what a scene requires.
// Each saving is timed as the same packing stepped with and without the work it skips (the
// engine's ExtraWork switches put it back without changing the trajectory), best of three
// interleaved repetitions on one thread, so that a load change on the machine hits both alike.
#include "bench_savings.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_packing.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/snapshot.h"

namespace silodem::app {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Variant {
  const char* name;
  const Packing* packing;
  EngineAids::ExtraWork extra;
};

// Particle-steps per second of each variant, best of `reps` rounds that each time every variant.
std::vector<Timing> bestOf(const std::vector<Variant>& vs, int steps, int reps) {
  std::vector<Timing> best(vs.size());
  for (int r = 0; r < reps; ++r)
    for (size_t k = 0; k < vs.size(); ++k) {
      const Timing t = timeSteps(*vs[k].packing, 1, steps, vs[k].extra);
      if (r == 0 || t.rate > best[k].rate) best[k] = t;
    }
  return best;
}

// Seconds per call of `measure` on the packing after a few steps, best of three batches.
template <class Measure>
double secondsPerCall(const Packing& pk, int calls, Measure measure) {
  SceneConfig c = pk.config;
  Simulation sim(c);
  sim.loadState(pk.state);
  sim.step(200);
  double best = 1e300;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = Clock::now();
    for (int k = 0; k < calls; ++k) measure(sim);
    best = std::min(best, since(t0) / calls);
  }
  return best;
}

}  // namespace

int runSavings(const BenchOptions& o) {
  const int n = o.smallN;
  const double radius = 5;
  std::fprintf(stderr, "bench: settling the packings (%d grains, R = %g d, with and without friction)...\n", n, radius);
  const Packing frictional = buildPacking(n, radius, "paper", o.cacheDir);
  const Packing frictionless = buildPacking(n, radius, "frictionless", o.cacheDir);
  EngineAids::ExtraWork none, rotation, tangential, immobilePairs, perGrain, farPairs;
  rotation.rotation = true;
  farPairs.farPairs = true;
  perGrain.perGrainProperties = true;
  tangential.tangential = true;
  immobilePairs.immobilePairs = true;
  const std::vector<Variant> vs{
      {"frictional scene, as needed", &frictional, none},
      {"frictional scene + pairs of immobile base grains", &frictional, immobilePairs},
      {"frictional scene + radius and mass read per grain", &frictional, perGrain},
      {"frictional scene + every listed pair tested each step", &frictional, farPairs},
      {"frictionless scene, as needed", &frictionless, none},
      {"frictionless scene + rotation integrated", &frictionless, rotation},
      {"frictionless scene + tangential springs and rotation", &frictionless, tangential},
  };
  const std::vector<Timing> t = bestOf(vs, o.steps, 3);

  // What the studies measure, against the cost of a step.
  studies::StudyConfig cfg = studies::presetConfig("upward-sweep", "quick");
  cfg.packing.radius = radius;
  const double stepSeconds = 1.0 / (t[0].rate / frictional.state.particles.size());
  const double seriesSeconds = secondsPerCall(frictional, 200, [&](const Simulation& s) {
    const studies::SeriesPoint p = studies::measureSeriesPoint(s, cfg);
    const double ke = studies::kineticEnergyPerParticle(s);
    if (!(p.z0 + ke > -1e300)) std::fprintf(stderr, "?");  // keeps the work observable
  });
  const double contactsSeconds = secondsPerCall(frictional, 50, [](const Simulation& s) {
    if (s.contacts().empty()) std::fprintf(stderr, "?");
  });
  const double stepsPerSample = cfg.measure.series_interval / frictional.config.dt;
  // A whole snapshot as a run takes it (measurements, fits, the grain and contact CSVs), with and
  // without its coarse-grained fields, written to a temporary folder.
  char folder[] = "/tmp/silodem-bench-snapshot-XXXXXX";
  const bool haveFolder = ::mkdtemp(folder) != nullptr;
  double snapshotSeconds = -1, coarseGrainedSnapshotSeconds = -1;
  if (haveFolder) {
    const std::string csv = std::string(folder) + "/start.csv";
    studies::StudyConfig plain = cfg, grained = cfg;
    plain.measure.cg_width = 0;
    snapshotSeconds = secondsPerCall(frictional, 3, [&](const Simulation& s) {
      studies::takeSnapshot(s, "start", 0, 0, plain, {}, csv, "start.csv");
    });
    coarseGrainedSnapshotSeconds = secondsPerCall(frictional, 3, [&](const Simulation& s) {
      studies::takeSnapshot(s, "start", 0, 0, grained, {}, csv, "start.csv");
    });
    std::error_code ec;
    std::filesystem::remove_all(folder, ec);
  }

  nlohmann::json out;
  out["steps"] = o.steps;
  out["threads"] = 1;
  out["particles"] = frictional.state.particles.size();
  out["method"] = "best of 3 interleaved repetitions per variant; particle-steps per second";
  auto rel = [&](size_t k, size_t base) { return t[k].rate / t[base].rate; };
  // Indices into vs.
  constexpr size_t kFrictional = 0, kImmobilePairs = 1, kPerGrain = 2, kFarPairs = 3, kFrictionless = 4,
                   kRotation = 5, kTangential = 6;
  for (size_t k = 0; k < vs.size(); ++k)
    out["variants"].push_back({{"name", vs[k].name},
                               {"particle_steps_per_second", t[k].rate},
                               {"neighbors_per_particle", t[k].neighborsPerParticle},
                               {"contacts_per_particle", t[k].contactsPerParticle}});
  out["savings"] = {
      {"immobile_pairs_speedup", rel(kFrictional, kImmobilePairs)},
      {"immobile_pair_list_fraction", 1 - t[kFrictional].neighborsPerParticle / t[kImmobilePairs].neighborsPerParticle},
      {"alike_grains_constants_speedup", rel(kFrictional, kPerGrain)},
      {"near_pairs_only_speedup", rel(kFrictional, kFarPairs)},
      {"rotation_speedup", rel(kFrictionless, kRotation)},
      {"tangential_and_rotation_speedup", rel(kFrictionless, kTangential)},
      {"frictionless_over_frictional", rel(kFrictionless, kFrictional)},
      {"series_sample_seconds", seriesSeconds},
      {"series_sample_in_steps", seriesSeconds / stepSeconds},
      {"series_overhead_at_interval", seriesSeconds / stepSeconds / stepsPerSample},
      {"series_interval_steps", stepsPerSample},
      {"contacts_seconds", contactsSeconds},
      {"contacts_in_steps", contactsSeconds / stepSeconds},
      {"snapshot_seconds", snapshotSeconds},
      {"coarse_grained_snapshot_seconds", coarseGrainedSnapshotSeconds},
      {"coarse_graining_width", cfg.measure.cg_width},
      {"coarse_graining_spacing", cfg.measure.cg_spacing}};
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("N = %zu particles, %d steps, 1 thread, best of 3:\n", frictional.state.particles.size(), o.steps);
  for (size_t k = 0; k < vs.size(); ++k)
    std::printf("  %-55s %.3g particle-steps/s (%.1f neighbours, %.2f contacts per particle)\n", vs[k].name,
                t[k].rate, t[k].neighborsPerParticle, t[k].contactsPerParticle);
  std::printf("savings:\n");
  std::printf("  never listing immobile pairs: %.3fx (they are %.2f %% of the list)\n", rel(kFrictional, kImmobilePairs),
              100 * (1 - t[kFrictional].neighborsPerParticle / t[kImmobilePairs].neighborsPerParticle));
  std::printf("  one radius and mass as constants (all grains alike): %.3fx\n", rel(kFrictional, kPerGrain));
  std::printf("  testing only the pairs within the second skin (%g d) each step: %.3fx\n", kNearSkin,
              rel(kFrictional, kFarPairs));
  std::printf("  skipping rotation without friction: %.3fx\n", rel(kFrictionless, kRotation));
  std::printf("  skipping tangential work, springs and rotation without friction: %.3fx\n", rel(kFrictionless, kTangential));
  std::printf("  a series sample (height, apparent mass, saturation stress, kinetic energy) costs %.3g ms = %.2f steps;\n"
              "    at the default interval (%g steps) it adds %.3f %% to the run; nothing is measured in between\n",
              1e3 * seriesSeconds, seriesSeconds / stepSeconds, stepsPerSample,
              100 * seriesSeconds / stepSeconds / stepsPerSample);
  std::printf("  the contact list of a snapshot (stress profiles, mobilisation) costs %.2f steps, once a snapshot\n",
              contactsSeconds / stepSeconds);
  if (snapshotSeconds > 0)
    std::printf("  a whole snapshot (measurements, fits, grain and contact CSVs) costs %.3g ms = %.0f steps; its\n"
                "    coarse-grained fields (w = %g d, grid %g d) add %.3g ms = %.0f steps; snapshots only, never per step\n",
                1e3 * snapshotSeconds, snapshotSeconds / stepSeconds, cfg.measure.cg_width, cfg.measure.cg_spacing,
                1e3 * (coarseGrainedSnapshotSeconds - snapshotSeconds),
                (coarseGrainedSnapshotSeconds - snapshotSeconds) / stepSeconds);
  return 0;
}

}  // namespace silodem::app
