#include "silodem/studies/wall_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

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

}  // namespace

std::string speedLabel(double speed) {
  char b[32];
  std::snprintf(b, sizeof b, "v_s=%+.3g", speed);
  return b;
}

WallRunResult runWall(const StudyConfig& cfg, const EngineState& packing, double speed,
                      const std::string& runDir, const std::string& tag, const RunControl& control) {
  Simulation sim(sceneFor(cfg));
  sim.setMaxOverlapAllowed(cfg.model.max_overlap);
  sim.loadState(packing);
  const double dt = cfg.model.dt;
  const double moveTime = cfg.sweep.move_time > 0 ? cfg.sweep.move_time : cfg.sweep.move_distance / std::fabs(speed);
  const int64_t moveSteps = std::max<int64_t>(1, std::llround(moveTime / dt));
  sim.setWallProgram(WallProgram({{moveSteps * dt, speed}}));
  const double t0 = sim.time();
  const int64_t n = static_cast<int64_t>(sim.particles().size());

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
  const auto wall0 = Clock::now();
  auto lastReport = wall0;
  int64_t particleSteps = 0;
  auto report = [&](const std::string& phase, double fraction) {
    if (!control.progress) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - lastReport).count() < control.progressInterval) return;
    lastReport = now;
    const double s = std::chrono::duration<double>(now - wall0).count();
    control.progress({phase, sim.time() - t0, sim.observe().wallDisplacement, fraction,
                      particleSteps / std::max(s, 1e-9), fraction > 0 ? s * (1 - fraction) / fraction : -1});
  };
  NumericalError err;
  auto advance = [&](int64_t steps, const char* phase) {
    if (steps <= 0) return;
    if (!sim.step(steps, &err))
      throw NumericalFailure(std::string(phase) + " " + name + ": " + err.message());
    particleSteps += steps * n;
  };

  Series series;
  snapshot("start");
  series.add(sim, cfg, 0, "move");
  // Integer step counts for every event, so the schedule has no round-off drift.
  std::vector<int64_t> snapSteps;
  for (double d : cfg.sweep.snapshot_distances) {
    const int64_t s = std::llround(d / std::fabs(speed) / dt);
    if (s > 0 && s < moveSteps) snapSteps.push_back(s);
  }
  std::sort(snapSteps.begin(), snapSteps.end());
  const int64_t seriesSteps = std::max<int64_t>(1, std::llround(cfg.measure.series_interval / dt));
  int64_t done = 0, nextSeries = seriesSteps;
  size_t nextSnap = 0;
  int moving = 0;
  while (done < moveSteps) {
    int64_t target = std::min(moveSteps, nextSeries);
    if (nextSnap < snapSteps.size()) target = std::min(target, snapSteps[nextSnap]);
    advance(target - done, "move");
    done = target;
    const double wd = sim.observe().wallDisplacement;
    if (done == nextSeries) {
      series.add(sim, cfg, wd, "move");
      nextSeries += seriesSteps;
    }
    if (nextSnap < snapSteps.size() && done == snapSteps[nextSnap]) {
      snapshot("moving-" + std::to_string(++moving));
      ++nextSnap;
    }
    report("move " + name, static_cast<double>(done) / moveSteps);
  }
  snapshot("stop");
  const double stopDistance = sim.observe().wallDisplacement;
  const double relaxStart = sim.time();
  bool settled = false;
  for (;;) {
    if (kineticEnergyPerParticle(sim) <= cfg.sweep.relax_threshold) { settled = true; break; }
    if (sim.time() - relaxStart >= cfg.sweep.relax_max_time) break;
    advance(seriesSteps, "relax");
    series.add(sim, cfg, stopDistance, "relax");
    report("relax " + name, (sim.time() - relaxStart) / cfg.sweep.relax_max_time);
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
