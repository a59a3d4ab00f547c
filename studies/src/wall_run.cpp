#include "silodem/studies/wall_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "silodem/studies/json_units.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/snapshot.h"

namespace silodem::studies {

namespace {

using Clock = std::chrono::steady_clock;

struct Series {
  std::vector<double> time, wallDistance, apparentMass, saturation, height, kinetic;
  std::vector<std::string> phase;
  void add(const Simulation& sim, const StudyConfig& cfg, double wallDistance, const char* ph) {
    const SeriesPoint p = measureSeriesPoint(sim, cfg);
    time.push_back(sim.time());
    this->wallDistance.push_back(wallDistance);
    apparentMass.push_back(p.apparentMass);
    saturation.push_back(p.saturation);
    height.push_back(p.z0);
    kinetic.push_back(kineticEnergyPerParticle(sim));
    phase.push_back(ph);
  }
  // Lossless, for checkpoints (json() drops NaN to null).
  nlohmann::json exact() const {
    return {{"time", exactNumbers(time)},          {"wall_distance", exactNumbers(wallDistance)},
            {"apparent_mass", exactNumbers(apparentMass)}, {"saturation", exactNumbers(saturation)},
            {"height", exactNumbers(height)},      {"kinetic", exactNumbers(kinetic)},
            {"phase", phase}};
  }
  static Series fromExact(const nlohmann::json& j) {
    Series s;
    s.time = readExactNumbers(j.at("time"));
    s.wallDistance = readExactNumbers(j.at("wall_distance"));
    s.apparentMass = readExactNumbers(j.at("apparent_mass"));
    s.saturation = readExactNumbers(j.at("saturation"));
    s.height = readExactNumbers(j.at("height"));
    s.kinetic = readExactNumbers(j.at("kinetic"));
    s.phase = j.at("phase").get<std::vector<std::string>>();
    const size_t n = s.time.size();
    for (size_t m : {s.wallDistance.size(), s.apparentMass.size(), s.saturation.size(), s.height.size(),
                     s.kinetic.size(), s.phase.size()})
      if (m != n) throw StateFileError("the series arrays differ in length");
    return s;
  }
  nlohmann::json json() const {
    return {{"time", quantities(time, "tau")},
            {"wall_distance", quantities(wallDistance, "d")},
            {"apparent_mass", quantities(apparentMass, "1")},
            {"saturation_stress", quantities(saturation, "mg/d^2")},
            {"height", quantities(height, "d")},
            {"kinetic_energy", quantities(kinetic, "mgd")},
            {"phase", phase}};
  }
};

double fitValue(const nlohmann::json& snapshot, const char* fit, const char* key) {
  const nlohmann::json& f = snapshot.at(fit);
  if (!f.value("ok", false) || !f.contains(key) || f[key]["value"].is_null())
    return std::numeric_limits<double>::quiet_NaN();
  return f[key]["value"].get<double>();
}

// A snapshot's measured part, losslessly; particles and contacts are re-made from a state.
nlohmann::json snapshotExact(const Snapshot& s) {
  return {{"label", s.label},
          {"time", exactNumber(s.time)},
          {"wall_distance", exactNumber(s.wallDistance)},
          {"z0", exactNumber(s.z0)},
          {"base_top", exactNumber(s.baseTop)},
          {"saturation", exactNumber(s.saturation)},
          {"apparent_mass", exactNumber(s.apparentMass)},
          {"json", s.json}};
}

Snapshot snapshotFromExact(const nlohmann::json& j) {
  Snapshot s;
  s.label = j.at("label").get<std::string>();
  s.time = readExactNumber(j.at("time"));
  s.wallDistance = readExactNumber(j.at("wall_distance"));
  s.z0 = readExactNumber(j.at("z0"));
  s.baseTop = readExactNumber(j.at("base_top"));
  s.saturation = readExactNumber(j.at("saturation"));
  s.apparentMass = readExactNumber(j.at("apparent_mass"));
  s.json = j.at("json");
  return s;
}

}  // namespace

std::string speedLabel(double speed) {
  char b[32];
  std::snprintf(b, sizeof b, "v_s=%+.3g", speed);
  return b;
}

WallRunResult runWall(const StudyConfig& cfg, const EngineState& packing, double speed,
                      const std::string& runDir, const std::string& tag, const RunControl& control,
                      Checkpointer* cp, const PhaseResume* resume) {
  const double dt = cfg.model.dt;
  const double moveTime = cfg.sweep.move_time > 0 ? cfg.sweep.move_time : cfg.sweep.move_distance / std::fabs(speed);
  // validate() bounds the steps (config_bounds.h); a config built in code that skipped it must
  // not have llround overflow into a one-step run reported as complete.
  if (!(moveTime / dt <= 9e18)) throw StudyError("the wall movement of " + std::to_string(moveTime) +
                                                 " tau does not fit a step count at dt = " + std::to_string(dt));
  const int64_t moveSteps = std::max<int64_t>(1, std::llround(moveTime / dt));
  // The run's first state: the packing with the wall program started. A resumed run re-makes
  // it for the start snapshot's particles and contacts.
  auto startSim = [&] {
    Simulation s(sceneFor(cfg));
    s.setMaxOverlapAllowed(cfg.model.max_overlap);
    s.loadState(packing);
    s.setWallProgram(WallProgram({{moveSteps * dt, speed}}));
    return s;
  };
  Simulation sim = startSim();
  const double t0 = sim.time();
  const int64_t n = static_cast<int64_t>(sim.particles().size());
  double zTop = 0;
  for (const Vec3& r : packing.particles.pos) zTop = std::max(zTop, r.z);
  const double energyLimit = kineticEnergyLimit(zTop, speed);

  std::vector<double> zInitial(sim.particles().size());
  for (size_t i = 0; i < zInitial.size(); ++i) zInitial[i] = sim.particles().pos[i].z;
  std::vector<Snapshot> snaps;
  auto snapshot = [&](const std::string& label) {
    const std::string rel = "snapshots/" + tag + "_" + label + ".csv";
    const Observables o = sim.observe();
    snaps.push_back(takeSnapshot(sim, label, sim.time() - t0, o.wallDisplacement, cfg, zInitial,
                                 runDir + "/" + rel, rel));
  };
  const std::string name = speedLabel(speed);
  auto wall0 = Clock::now();
  auto lastReport = wall0;
  int64_t particleSteps = 0;
  // Rate and ETA count this session of the phase only (a resumed one starts part-way).
  int64_t steps0 = -1;
  double fraction0 = 0;
  std::string phase0;
  auto report = [&](const std::string& phase, double fraction) {
    if (!control.progress) return;
    const auto now = Clock::now();
    if (phase != phase0) { phase0 = phase; steps0 = particleSteps; fraction0 = fraction; lastReport = wall0 = now; }
    if (std::chrono::duration<double>(now - lastReport).count() < control.progressInterval) return;
    lastReport = now;
    const double s = std::chrono::duration<double>(now - wall0).count();
    const double f = fraction - fraction0;
    control.progress({phase, sim.time() - t0, sim.observe().wallDisplacement, fraction,
                      (particleSteps - steps0) / std::max(s, 1e-9), f > 0 ? s * (1 - fraction) / f : -1});
  };
  NumericalError err;
  auto advance = [&](int64_t steps, const char* phase) {
    if (steps <= 0) return;
    if (!sim.step(steps, &err))
      throw NumericalFailure(std::string(phase) + " " + name + ": " + err.message());
    particleSteps += steps * n;
    checkKineticEnergy(sim, energyLimit, std::string(phase) + " " + name);
  };

  // Integer step counts for every event, so the schedule has no round-off drift; the loops
  // below step at most kChunkSteps at a time and may checkpoint after any chunk.
  std::vector<int64_t> snapSteps;
  // Distances this run's wall does not reach (a slow wall for t_s) are listed in its result:
  // validate() refuses only those no run of the sweep reaches.
  std::vector<double> beyondMove;
  for (double d : cfg.sweep.snapshot_distances) {
    const int64_t s = std::llround(d / std::fabs(speed) / dt);
    if (s > 0 && s < moveSteps) snapSteps.push_back(s);
    else if (s >= moveSteps) beyondMove.push_back(d);
  }
  std::sort(snapSteps.begin(), snapSteps.end());
  const int64_t seriesSteps = std::max<int64_t>(1, std::llround(cfg.measure.series_interval / dt));

  Series series;
  std::string stage = "move";
  int64_t done = 0, nextSeries = seriesSteps;
  size_t nextSnap = 0;
  int moving = 0;
  double stopDistance = 0, relaxStart = 0;
  int64_t chunkLeft = 0;  // relaxing: steps left until the next series sample and check
  std::vector<EngineState> keptStop;  // the stop snapshot's state, while relaxing

  if (resume) {
    const nlohmann::json& ph = resume->phase;
    try {
      stage = ph.at("tag").get<std::string>();
      if (stage != "move" && stage != "relax") throw StateFileError("phase \"" + stage + "\" is not a wall run's");
      if (ph.at("run") != tag || readExactNumber(ph.at("speed")) != speed || ph.at("move_steps") != moveSteps)
        throw StateFileError("it is of run " + ph.at("run").dump() + ", not of " + tag + " at " + name);
      particleSteps = ph.at("particle_steps").get<int64_t>();
      series = Series::fromExact(ph.at("series"));
      for (const nlohmann::json& j : ph.at("snapshots")) snaps.push_back(snapshotFromExact(j));
      done = ph.at("done").get<int64_t>();
      nextSeries = ph.at("next_series").get<int64_t>();
      nextSnap = ph.at("next_snap").get<size_t>();
      moving = ph.at("moving").get<int>();
      if (stage == "relax") {
        stopDistance = readExactNumber(ph.at("stop_distance"));
        relaxStart = readExactNumber(ph.at("relax_start"));
        chunkLeft = ph.at("chunk_left").get<int64_t>();
      }
    } catch (const nlohmann::json::exception& e) {
      throw StateFileError(resume->source + ": checkpoint of " + tag + " is incomplete: " + e.what());
    } catch (const StateFileError& e) {
      throw StateFileError(resume->source + ": checkpoint of " + tag + ": " + e.what());
    }
    const bool relaxing = stage == "relax";
    if (resume->state.particles.size() != static_cast<size_t>(n) || snaps.empty() || snaps.front().label != "start" ||
        resume->kept.size() != (relaxing ? 1u : 0u) ||
        (relaxing && resume->kept[0].particles.size() != static_cast<size_t>(n)) || done < 0 ||
        done > moveSteps || nextSnap > snapSteps.size() || chunkLeft < 0 || chunkLeft > seriesSteps ||
        (relaxing && (done != moveSteps || snaps.back().label != "stop")))
      throw StateFileError(resume->source + ": checkpoint of " + tag + " does not match its config or packing");
    try {
      sim.loadState(resume->state);
    } catch (const std::invalid_argument& e) {
      throw StateFileError(resume->source + ": checkpoint of " + tag + ": " + e.what());
    }
    // The snapshots that later measurements compare with: start (the packing) and stop.
    {
      const Simulation s0 = startSim();
      snaps.front().particles = s0.particles();
      snaps.front().contacts = s0.contacts();
    }
    if (relaxing) {
      keptStop.push_back(resume->kept[0]);
      Simulation s1(sceneFor(cfg));
      try {
        s1.loadState(keptStop[0]);
      } catch (const std::invalid_argument& e) {
        throw StateFileError(resume->source + ": checkpoint of " + tag + ", stop snapshot: " + e.what());
      }
      snaps.back().particles = s1.particles();
      snaps.back().contacts = s1.contacts();
    }
  } else {
    snapshot("start");
    series.add(sim, cfg, 0, "move");
  }

  auto checkpoint = [&] {
    if (!cp || !cp->due()) return;
    nlohmann::json ph = {{"tag", stage},
                         {"run", tag},
                         {"speed", exactNumber(speed)},
                         {"move_steps", moveSteps},
                         {"particle_steps", particleSteps},
                         {"done", done},
                         {"next_series", nextSeries},
                         {"next_snap", nextSnap},
                         {"moving", moving},
                         {"series", series.exact()},
                         {"snapshots", nlohmann::json::array()}};
    for (const Snapshot& s : snaps) ph["snapshots"].push_back(snapshotExact(s));
    std::vector<const EngineState*> kept;
    if (stage == "relax") {
      ph["stop_distance"] = exactNumber(stopDistance);
      ph["relax_start"] = exactNumber(relaxStart);
      ph["chunk_left"] = chunkLeft;
      kept.push_back(&keptStop[0]);
    }
    cp->write(ph, sim.saveState(), kept);
  };

  if (stage == "move") {
    while (done < moveSteps) {
      int64_t target = std::min(moveSteps, nextSeries);
      if (nextSnap < snapSteps.size()) target = std::min(target, snapSteps[nextSnap]);
      const int64_t s = std::min(target - done, kChunkSteps);
      advance(s, "move");
      done += s;
      if (done == target) {
        const double wd = sim.observe().wallDisplacement;
        if (done == nextSeries) {
          series.add(sim, cfg, wd, "move");
          nextSeries += seriesSteps;
        }
        if (nextSnap < snapSteps.size() && done == snapSteps[nextSnap]) {
          snapshot("moving-" + std::to_string(++moving));
          ++nextSnap;
        }
      }
      report("move " + name, static_cast<double>(done) / moveSteps);
      checkpoint();
    }
    snapshot("stop");
    stopDistance = sim.observe().wallDisplacement;
    relaxStart = sim.time();
    stage = "relax";
    if (cp) keptStop.push_back(sim.saveState());
  }
  bool settled = false;
  for (;;) {
    if (chunkLeft == 0) {
      if (kineticEnergyPerParticle(sim) <= cfg.sweep.relax_threshold) { settled = true; break; }
      if (sim.time() - relaxStart >= cfg.sweep.relax_max_time) break;
      chunkLeft = seriesSteps;
    }
    const int64_t s = std::min(chunkLeft, kChunkSteps);
    advance(s, "relax");
    chunkLeft -= s;
    if (chunkLeft == 0) series.add(sim, cfg, stopDistance, "relax");
    report("relax " + name, (sim.time() - relaxStart) / cfg.sweep.relax_max_time);
    checkpoint();
  }
  snapshot("relaxed");
  const Snapshot& start = snaps.front();
  const Snapshot& stop = snaps[snaps.size() - 2];
  const Snapshot& relaxed = snaps.back();

  WallRunResult out;
  out.particleSteps = particleSteps;
  nlohmann::json& run = out.run;
  run["label"] = name;
  run["tag"] = tag;
  run["wall_velocity"] = quantity(speed, "d/tau");
  run["move_time"] = quantity(moveSteps * dt, "tau");
  run["move_distance"] = quantity(speed * moveSteps * dt, "d");
  run["relax_time"] = quantity(sim.time() - relaxStart, "tau");
  run["relaxed_to_threshold"] = settled;
  run["snapshots"] = nlohmann::json::array();
  for (const Snapshot& s : snaps) run["snapshots"].push_back(s.json);
  run["snapshot_distances_beyond_move"] = quantities(beyondMove, "d");
  run["series"] = series.json();
  run["displacements"] = {displacementJson(start, stop, "movement", cfg),
                          displacementJson(stop, relaxed, "relaxation", cfg)};

  // Headline numbers: the minimum of the saturation stress while moving, and the final state.
  double minSat = std::numeric_limits<double>::infinity(), minAt = 0;
  for (size_t k = 0; k < series.time.size(); ++k)
    if (series.phase[k] == "move" && std::isfinite(series.saturation[k]) && series.saturation[k] < minSat) {
      minSat = series.saturation[k];
      minAt = series.wallDistance[k];
    }
  nlohmann::json& sum = out.summary;
  sum["label"] = name;
  sum["wall_velocity"] = quantity(speed, "d/tau");
  sum["move_distance"] = quantity(speed * moveSteps * dt, "d");
  sum["initial_saturation_stress"] = quantity(start.saturation, "mg/d^2");
  sum["min_saturation_stress"] = quantity(minSat, "mg/d^2");
  sum["min_saturation_wall_distance"] = quantity(minAt, "d");
  sum["stop_saturation_stress"] = quantity(stop.saturation, "mg/d^2");
  sum["final_saturation_stress"] = quantity(relaxed.saturation, "mg/d^2");
  sum["initial_apparent_mass"] = quantity(start.apparentMass, "1");
  sum["final_apparent_mass"] = quantity(relaxed.apparentMass, "1");
  sum["final_kappa"] = quantity(fitValue(relaxed.json, "janssen", "kappa"), "1");
  sum["final_l"] = quantity(fitValue(relaxed.json, "janssen", "l"), "d");
  sum["height_change_percent"] = quantity(100 * (relaxed.z0 - start.z0) / start.z0, "1");
  return out;
}

}  // namespace silodem::studies
