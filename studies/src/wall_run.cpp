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

void addSample(SeriesResult& s, const Simulation& sim, const StudyConfig& cfg, double wallDistance, const char* phase) {
  const SeriesPoint p = measureSeriesPoint(sim, cfg);
  s.time.push_back(sim.time());
  s.wallDistance.push_back(wallDistance);
  s.apparentMass.push_back(p.apparentMass);
  s.saturationStress.push_back(p.saturation);
  s.height.push_back(p.z0);
  s.kineticEnergy.push_back(kineticEnergyPerParticle(sim));
  s.phase.push_back(phase);
}

}  // namespace

std::string speedLabel(double speed) {
  char b[32];
  std::snprintf(b, sizeof b, "v_s=%+.3g", speed);
  return b;
}

WallRunOutcome runWall(const StudyConfig& cfg, const EngineState& packing, double speed,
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

  SeriesResult series;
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
      series = seriesFromJson(ph.at("series"));
      for (const nlohmann::json& j : ph.at("snapshots")) snaps.push_back({snapshotFromJson(j), {}, {}});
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
    } catch (const ResultFormatError& e) {
      throw StateFileError(resume->source + ": checkpoint of " + tag + " is incomplete: " + e.what());
    } catch (const StateFileError& e) {
      throw StateFileError(resume->source + ": checkpoint of " + tag + ": " + e.what());
    }
    const bool relaxing = stage == "relax";
    if (resume->state.particles.size() != static_cast<size_t>(n) || snaps.empty() || snaps.front().measured.label != "start" ||
        resume->kept.size() != (relaxing ? 1u : 0u) ||
        (relaxing && resume->kept[0].particles.size() != static_cast<size_t>(n)) || done < 0 ||
        done > moveSteps || nextSnap > snapSteps.size() || chunkLeft < 0 || chunkLeft > seriesSteps ||
        (relaxing && (done != moveSteps || snaps.back().measured.label != "stop")))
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
    addSample(series, sim, cfg, 0, "move");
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
                         {"series", toJson(series)},
                         {"snapshots", nlohmann::json::array()}};
    for (const Snapshot& s : snaps) ph["snapshots"].push_back(toJson(s.measured));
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
          addSample(series, sim, cfg, wd, "move");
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
    if (chunkLeft == 0) addSample(series, sim, cfg, stopDistance, "relax");
    report("relax " + name, (sim.time() - relaxStart) / cfg.sweep.relax_max_time);
    checkpoint();
  }
  snapshot("relaxed");
  const Snapshot& start = snaps.front();
  const Snapshot& stop = snaps[snaps.size() - 2];
  const Snapshot& relaxed = snaps.back();

  WallRunOutcome out;
  out.particleSteps = particleSteps;
  WallRunResult& run = out.run;
  run.label = name;
  run.tag = tag;
  run.wallVelocity = speed;
  run.moveTime = moveSteps * dt;
  run.moveDistance = speed * moveSteps * dt;
  run.relaxTime = sim.time() - relaxStart;
  run.relaxedToThreshold = settled;
  for (const Snapshot& s : snaps) run.snapshots.push_back(s.measured);
  run.snapshotDistancesBeyondMove = beyondMove;
  run.series = std::move(series);
  run.displacements = {measureDisplacement(start, stop, "movement", cfg),
                       measureDisplacement(stop, relaxed, "relaxation", cfg)};
  out.summary = runSummary(run);
  return out;
}

}  // namespace silodem::studies
