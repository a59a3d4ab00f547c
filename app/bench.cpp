#include "bench.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "bench_packing.h"
#include "core_round_trip.h"
#include "silodem/engine/simulation.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/lammps_deck.h"

namespace silodem::app {

namespace {

// Two one-thread runs of the packing at once, as one per core: each one's rate over `alone`.
// Why: the host may give the VM's two cores to two hardware threads of one core, or otherwise
// share what they need; then two threads cannot gain, whatever the engine does. The round
// trip does not show it (it is short then too).
std::pair<double, double> twoOneThreadRunsAtOnce(const Packing& pk, int steps, double alone) {
  Timing a{}, b{};
  std::thread other([&] { a = timeSteps(pk, 1, steps); });
  b = timeSteps(pk, 1, steps);
  other.join();
  return {a.rate / alone, b.rate / alone};
}

// The stages a thread times within the steps' region, in us a step (`us`: 1e6 / steps).
nlohmann::json stagesWithinTheSteps(const StageTimings& st, double us) {
  return {{"drift_and_move_check", st.drift * us}, {"near_build", st.nearBuild * us},
          {"pair_forces", st.pairForces * us},     {"walls", st.walls * us},
          {"gather_kick_and_drift", st.kick * us}, {"barrier_wait", st.barrierWait * us}};
}

void writeLammpsData(const Packing& pk, const std::string& path) {
  studies::writeFileAtomic(path, studies::lammpsDataText(pk.state.particles, pk.radius, 0.0,
                                                         "silodem bench packing: type 1 mobile, type 2 immobile base"));
}

}  // namespace

int runBench(const BenchOptions& o) {
  nlohmann::json out;
  out["variant"] = o.variant;
  out["steps"] = o.steps;
  out["fixed_team"] = o.fixedTeam;
  out["dt"] = 1e-4;
  out["skin"] = SceneConfig{}.skin;
  out["particle_steps_counts"] = "all particles (mobile and base) per step, as LAMMPS counts atoms";
  double headline = 0;
  // Before and after the timings: the host can move the cores while they run.
  std::vector<double> roundTrips{coreRoundTripNs()};
  struct Case { const char* name; int n; double radius; };
  std::vector<Case> cases{{"small", o.smallN, 5.0}};
  if (o.largeN > 0) cases.push_back({"large", o.largeN, 10.0});
  if (o.hugeN > 0) cases.push_back({"huge", o.hugeN, 20.0});
  for (const Case& cs : cases) {
    std::fprintf(stderr, "bench: settling the %s packing (%d grains, R = %g d)...\n", cs.name, cs.n, cs.radius);
    const Packing pk = buildPacking(cs.n, cs.radius, o.variant, o.cacheDir);
    if (!o.lammpsData.empty() && std::string(cs.name) == "small") writeLammpsData(pk, o.lammpsData);
    nlohmann::json jc;
    jc["mobile"] = cs.n;
    jc["particles"] = pk.state.particles.size();
    jc["radius"] = cs.radius;
    for (int t : o.threads) {
      const Timing tm = timeSteps(pk, t, o.steps, {}, o.fixedTeam);
      const double perGrain = static_cast<double>(tm.engineBytes) / static_cast<double>(pk.state.particles.size());
      // Stage times per step; thread 0's view, then each thread's. Thread 0 waits for no one
      // after its pair forces (simulation.cpp), so with several threads its wait for the others
      // is at the barrier. Up to session 18 that wait fell in "drift_and_move_check" (and a near
      // build's), and before session 17 it was spread over the stages: those tables compare
      // with these only in their sums.
      const StageTimings& st = tm.stages;
      const double hotPerBuild = st.nearBuilds > 0 ? static_cast<double>(st.hotGrains) / st.nearBuilds : 0;
      const double us = 1e6 / static_cast<double>(std::max<int64_t>(1, st.steps));
      // The drift rides with the kick before it (simulation.cpp), so "drift_and_move_check" is
      // a region's first drift and each step's move check; the wait there for the other
      // threads' largest moves is "barrier_wait".
      nlohmann::json stages = stagesWithinTheSteps(st, us);
      stages["list_build"] = st.rebuild * us;
      stages["checks"] = st.checks * us;
      // Each thread's stages within the steps, with its two waits, per step it ran (the team
      // may have run some steps on fewer threads).
      nlohmann::json perThread = nlohmann::json::array();
      auto threadUs = [](const StageTimings& th) { return 1e6 / static_cast<double>(std::max<int64_t>(1, th.steps)); };
      for (const StageTimings& th : tm.threadStages) {
        nlohmann::json j = stagesWithinTheSteps(th, threadUs(th));
        j["steps"] = th.steps;
        j["wait_for_earlier_threads"] = th.flagWait * threadUs(th);
        perThread.push_back(j);
      }
      if (!o.json) {
        std::printf("%-5s N=%zu R=%g threads=%d steps=%d skin=%g: %.3g particle-steps/s "
                    "(%.2f s, %lld rebuilds, %.1f neighbours, %.1f near and %.2f contacts per particle, "
                    "%.0f B a grain, ended on %d thread%s)\n",
                    cs.name, pk.state.particles.size(), cs.radius, t, o.steps, SceneConfig{}.skin, tm.rate,
                    tm.seconds, static_cast<long long>(tm.rebuilds), tm.neighborsPerParticle,
                    tm.nearPerParticle, tm.contactsPerParticle, perGrain, tm.activeThreads,
                    tm.activeThreads == 1 ? "" : "s");
        std::printf("      us a step: move check %.1f, list build %.1f (renumberings %lld, %lld more found in "
                    "order), near build %.1f (%lld, %.1f hot grains "
                    "a build, second skin %.3g d at the end), pair forces %.1f, walls %.1f, "
                    "gather+kick+drift %.1f, barrier wait %.1f, checks %.1f\n",
                    st.drift * us, st.rebuild * us, static_cast<long long>(st.renumberings),
                    static_cast<long long>(st.renumberingsInOrder), st.nearBuild * us,
                    static_cast<long long>(st.nearBuilds),
                    hotPerBuild, st.nearSkin, st.pairForces * us, st.walls * us, st.kick * us, st.barrierWait * us,
                    st.checks * us);
        if (t > 1)
          for (size_t q = 0; q < tm.threadStages.size(); ++q) {
            const StageTimings& th = tm.threadStages[q];
            const double ut = threadUs(th);
            std::printf("      thread %zu (%lld of %lld steps): move check %.1f, near build %.1f, pair forces %.1f, "
                        "walls %.1f, wait for earlier threads %.1f, gather+kick+drift %.1f, barrier wait %.1f\n",
                        q, static_cast<long long>(th.steps), static_cast<long long>(st.steps), th.drift * ut,
                        th.nearBuild * ut, th.pairForces * ut, th.walls * ut, th.flagWait * ut, th.kick * ut,
                        th.barrierWait * ut);
          }
      }
      jc["threads"][std::to_string(t)] = {{"particle_steps_per_second", tm.rate}, {"seconds", tm.seconds},
                                          {"rebuilds", tm.rebuilds},
                                          {"neighbors_per_particle", tm.neighborsPerParticle},
                                          {"near_entries_per_particle", tm.nearPerParticle},
                                          {"contacts_per_particle", tm.contactsPerParticle},
                                          {"near_builds", tm.stages.nearBuilds},
                                          {"renumberings", tm.stages.renumberings},
                                          {"renumberings_found_in_order", tm.stages.renumberingsInOrder},
                                          {"hot_grains_a_near_build", hotPerBuild},
                                          {"second_skin_at_end", tm.stages.nearSkin},
                                          {"ns_per_particle_step", 1e9 / tm.rate},
                                          {"active_threads_at_end", tm.activeThreads},
                                          {"stage_microseconds_per_step", stages},
                                          {"thread_stage_microseconds_per_step", perThread}};
      jc["engine_bytes_per_particle"] = perGrain;
      if (std::string(cs.name) == "small" && t == 1) headline = tm.rate;
    }
    if (jc["threads"].contains("1") && jc["threads"].contains("2") && std::string(cs.name) == "small") {
      const auto [ra, rb] =
          twoOneThreadRunsAtOnce(pk, o.steps, jc["threads"]["1"]["particle_steps_per_second"].get<double>());
      jc["two_one_thread_runs_at_once"] = {ra, rb};
      if (!o.json)
        std::printf("      two one-thread runs at once: each at %.2f and %.2f of one alone (about 1: the cores are "
                    "the VM's own)\n",
                    ra, rb);
    }
    if (jc["threads"].contains("1") && jc["threads"].contains("2"))
      jc["speedup_2_threads"] = jc["threads"]["2"]["particle_steps_per_second"].get<double>() /
                                jc["threads"]["1"]["particle_steps_per_second"].get<double>();
    // A grain's cost against the small packing's, one thread each (the size sweep's number).
    if (jc["threads"].contains("1") && headline > 0 && std::string(cs.name) != "small")
      jc["cost_per_grain_vs_small"] = headline / jc["threads"]["1"]["particle_steps_per_second"].get<double>();
    out["packings"][cs.name] = jc;
  }
  roundTrips.push_back(coreRoundTripNs());
  out["core_round_trip_ns"] = {{"before", roundTrips[0]}, {"after", roundTrips[1]}};

  out["particle_steps_per_second"] = headline;
  if (o.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    auto ns = [](double v) { return v > 0 ? std::to_string(static_cast<long>(v + 0.5)) + " ns" : std::string("n/a"); };
    std::string costs;
    for (const char* name : {"large", "huge"})
      if (out["packings"].contains(name) && out["packings"][name].contains("cost_per_grain_vs_small")) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.3f", costs.empty() ? "" : ", ", name,
                      out["packings"][name]["cost_per_grain_vs_small"].get<double>());
        costs += buf;
      }
    if (!costs.empty())
      std::printf("a grain's cost on one thread against the small packing: %s\n", costs.c_str());
    std::printf("core-to-core round trip: %s before, %s after the timings (the two-thread rates depend on it)\n",
                ns(roundTrips[0]).c_str(), ns(roundTrips[1]).c_str());
    std::printf("particle-steps/s: %.6g\n", headline);
  }
  return 0;
}

}  // namespace silodem::app
