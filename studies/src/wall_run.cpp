#include "silodem/studies/wall_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
  appendSeriesSample(s, sim.time(), wallDistance, measureSeriesPoint(sim, cfg), kineticEnergyPerParticle(sim), phase);
}

// Where a run stands: everything its checkpoint holds besides the simulation.
struct Position {
  std::string stage = "move";  // "move", then "relax"
  int64_t particleSteps = 0;
  int64_t done = 0;            // movement steps done
  int64_t nextSeries = 0;      // the movement step of the next series sample
  size_t nextSnap = 0;         // the next of Schedule::snapSteps
  int moving = 0;              // moving snapshots taken
  double stopDistance = 0, relaxStart = 0;
  int64_t chunkLeft = 0;       // relaxing: steps left until the next series sample and check
  SeriesResult series;
};

// One wall run as an object: its phases are methods, its position is data a checkpoint holds.
class WallRun {
 public:
  WallRun(const StudyConfig& cfg, const EngineState& packing, double speed, const std::string& runDir,
          const std::string& tag, const RunControl& control, Checkpointer* cp)
      : cfg_(cfg), packing_(packing), speed_(speed), runDir_(runDir), tag_(tag), name_(speedLabel(speed)),
        control_(control), cp_(cp), plan_(scheduleFor(cfg, speed)), sim_(startSim()), t0_(sim_.time()),
        n_(static_cast<int64_t>(sim_.particles().size())) {
    double zTop = 0;
    for (const Vec3& r : packing.particles.pos) zTop = std::max(zTop, r.z);
    energyLimit_ = kineticEnergyLimit(zTop, speed);
    zInitial_.resize(sim_.particles().size());
    for (size_t i = 0; i < zInitial_.size(); ++i) zInitial_[i] = sim_.particles().pos[i].z;
    at_.nextSeries = plan_.seriesSteps;
  }

  void start() {
    snapshot("start");
    addSample(at_.series, sim_, cfg_, 0, "move");
  }

  void resumeFrom(const PhaseResume& resume);

  WallRunOutcome run() {
    if (at_.stage == "move") move();
    const bool settled = relax();
    snapshot("relaxed");
    return outcome(settled);
  }

 private:
  // The run's first state: the packing with the wall program started. A resumed run re-makes
  // it for the start snapshot's particles and contacts.
  Simulation startSim() const {
    Simulation s(sceneFor(cfg_));
    s.setMaxOverlapAllowed(cfg_.model.max_overlap);
    s.loadState(packing_);
    s.setWallProgram(WallProgram({{plan_.moveSteps * cfg_.model.dt, speed_}}));
    return s;
  }

  void snapshot(const std::string& label) {
    const std::string rel = "snapshots/" + tag_ + "_" + label + ".csv";
    snaps_.push_back(takeSnapshot(sim_, label, sim_.time() - t0_, sim_.observe().wallDisplacement, cfg_, zInitial_,
                                  runDir_ + "/" + rel, rel));
  }

  void advance(int64_t steps, const char* phase) {
    if (steps <= 0) return;
    NumericalError err;
    applyThreads(control_, sim_);
    if (!sim_.step(steps, &err)) throw NumericalFailure(std::string(phase) + " " + name_ + ": " + err.message());
    at_.particleSteps += steps * n_;
    checkKineticEnergy(sim_, energyLimit_, std::string(phase) + " " + name_);
  }

  // Rate and ETA count this session of the phase only (a resumed one starts part-way).
  void report(const std::string& phase, double fraction) {
    if (!control_.progress) return;
    const auto now = Clock::now();
    if (phase != phase0_) {
      phase0_ = phase;
      steps0_ = at_.particleSteps;
      fraction0_ = fraction;
      lastReport_ = wall0_ = now;
    }
    if (std::chrono::duration<double>(now - lastReport_).count() < control_.progressInterval) return;
    lastReport_ = now;
    const double s = std::chrono::duration<double>(now - wall0_).count();
    const double f = fraction - fraction0_;
    control_.progress({phase, sim_.time() - t0_, sim_.observe().wallDisplacement, fraction,
                       (at_.particleSteps - steps0_) / std::max(s, 1e-9), f > 0 ? s * (1 - fraction) / f : -1,
                       at_.stage == "relax" ? lastKineticEnergy_ : -1});
  }

  void checkpoint() {
    if (!cp_ || !cp_->due()) return;
    nlohmann::json ph = {{"tag", at_.stage},
                         {"run", tag_},
                         {"speed", exactNumber(speed_)},
                         {"move_steps", plan_.moveSteps},
                         {"particle_steps", at_.particleSteps},
                         {"done", at_.done},
                         {"next_series", at_.nextSeries},
                         {"next_snap", at_.nextSnap},
                         {"moving", at_.moving},
                         {"series", toJson(at_.series)},
                         {"snapshots", nlohmann::json::array()}};
    for (const Snapshot& s : snaps_) ph["snapshots"].push_back(toJson(s.measured));
    std::vector<const EngineState*> kept;
    if (at_.stage == "relax") {
      ph["stop_distance"] = exactNumber(at_.stopDistance);
      ph["relax_start"] = exactNumber(at_.relaxStart);
      ph["chunk_left"] = at_.chunkLeft;
      kept.push_back(&keptStop_[0]);
    }
    cp_->write(ph, sim_.saveState(), kept);
  }

  // The wall moves for Schedule::moveSteps, in chunks of at most kChunkSteps, sampling the
  // series and taking the moving snapshots on their steps; then the stop snapshot.
  void move() {
    while (at_.done < plan_.moveSteps) {
      int64_t target = std::min(plan_.moveSteps, at_.nextSeries);
      if (at_.nextSnap < plan_.snapSteps.size()) target = std::min(target, plan_.snapSteps[at_.nextSnap]);
      const int64_t s = std::min(target - at_.done, kChunkSteps);
      advance(s, "move");
      at_.done += s;
      if (at_.done == target) {
        const double wd = sim_.observe().wallDisplacement;
        if (at_.done == at_.nextSeries) {
          addSample(at_.series, sim_, cfg_, wd, "move");
          at_.nextSeries += plan_.seriesSteps;
        }
        if (at_.nextSnap < plan_.snapSteps.size() && at_.done == plan_.snapSteps[at_.nextSnap]) {
          snapshot("moving-" + std::to_string(++at_.moving));
          ++at_.nextSnap;
        }
      }
      report("move " + name_, static_cast<double>(at_.done) / plan_.moveSteps);
      checkpoint();
    }
    snapshot("stop");
    at_.stopDistance = sim_.observe().wallDisplacement;
    at_.relaxStart = sim_.time();
    at_.stage = "relax";
    if (cp_) keptStop_.push_back(sim_.saveState());
  }

  // Relaxes, checking the kinetic energy every series interval, until it is below the
  // threshold (true) or the time is up (false).
  bool relax() {
    for (;;) {
      if (at_.chunkLeft == 0) {
        lastKineticEnergy_ = kineticEnergyPerParticle(sim_);
        if (lastKineticEnergy_ <= cfg_.sweep.relax_threshold) return true;
        if (sim_.time() - at_.relaxStart >= cfg_.sweep.relax_max_time) return false;
        at_.chunkLeft = plan_.seriesSteps;
      }
      const int64_t s = std::min(at_.chunkLeft, kChunkSteps);
      advance(s, "relax");
      at_.chunkLeft -= s;
      if (at_.chunkLeft == 0) addSample(at_.series, sim_, cfg_, at_.stopDistance, "relax");
      report("relax " + name_, (sim_.time() - at_.relaxStart) / cfg_.sweep.relax_max_time);
      checkpoint();
    }
  }

  WallRunOutcome outcome(bool settled) {
    WallRunOutcome out;
    out.particleSteps = at_.particleSteps;
    out.run = assembleWallRun(cfg_, speed_, tag_, plan_.moveSteps, sim_.time() - at_.relaxStart, settled, snaps_,
                              plan_.beyondMove, std::move(at_.series));
    out.summary = runSummary(out.run);
    return out;
  }

  const StudyConfig& cfg_;
  const EngineState& packing_;
  const double speed_;
  const std::string runDir_, tag_, name_;
  const RunControl& control_;
  Checkpointer* cp_;
  const Schedule plan_;
  Simulation sim_;
  const double t0_;
  const int64_t n_;
  double energyLimit_ = 0;
  double lastKineticEnergy_ = -1;  // mgd a grain at the relax's last check, for the progress line
  std::vector<double> zInitial_;
  Position at_;
  std::vector<Snapshot> snaps_;
  std::vector<EngineState> keptStop_;  // the stop snapshot's state, while relaxing
  // Progress reporting.
  Clock::time_point wall0_ = Clock::now(), lastReport_ = wall0_;
  int64_t steps0_ = -1;
  double fraction0_ = 0;
  std::string phase0_;
};

void WallRun::resumeFrom(const PhaseResume& resume) {
  const nlohmann::json& ph = resume.phase;
  try {
    at_.stage = ph.at("tag").get<std::string>();
    if (at_.stage != "move" && at_.stage != "relax")
      throw StateFileError("phase \"" + at_.stage + "\" is not a wall run's");
    if (ph.at("run") != tag_ || readExactNumber(ph.at("speed")) != speed_ || ph.at("move_steps") != plan_.moveSteps)
      throw StateFileError("it is of run " + ph.at("run").dump() + ", not of " + tag_ + " at " + name_);
    at_.particleSteps = ph.at("particle_steps").get<int64_t>();
    at_.series = seriesFromJson(ph.at("series"));
    for (const nlohmann::json& j : ph.at("snapshots")) snaps_.push_back({snapshotFromJson(j), {}, {}});
    at_.done = ph.at("done").get<int64_t>();
    at_.nextSeries = ph.at("next_series").get<int64_t>();
    at_.nextSnap = ph.at("next_snap").get<size_t>();
    at_.moving = ph.at("moving").get<int>();
    if (at_.stage == "relax") {
      at_.stopDistance = readExactNumber(ph.at("stop_distance"));
      at_.relaxStart = readExactNumber(ph.at("relax_start"));
      at_.chunkLeft = ph.at("chunk_left").get<int64_t>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw StateFileError(resume.source + ": checkpoint of " + tag_ + " is incomplete: " + e.what());
  } catch (const ResultFormatError& e) {
    throw StateFileError(resume.source + ": checkpoint of " + tag_ + " is incomplete: " + e.what());
  } catch (const StateFileError& e) {
    throw StateFileError(resume.source + ": checkpoint of " + tag_ + ": " + e.what());
  }
  const bool relaxing = at_.stage == "relax";
  if (resume.state.particles.size() != static_cast<size_t>(n_) || snaps_.empty() ||
      snaps_.front().measured.label != "start" || resume.kept.size() != (relaxing ? 1u : 0u) ||
      (relaxing && resume.kept[0].particles.size() != static_cast<size_t>(n_)) || at_.done < 0 ||
      at_.done > plan_.moveSteps || at_.nextSnap > plan_.snapSteps.size() || at_.chunkLeft < 0 ||
      at_.chunkLeft > plan_.seriesSteps ||
      (relaxing && (at_.done != plan_.moveSteps || snaps_.back().measured.label != "stop")))
    throw StateFileError(resume.source + ": checkpoint of " + tag_ + " does not match its config or packing");
  try {
    sim_.loadState(resume.state);
  } catch (const std::invalid_argument& e) {
    throw StateFileError(resume.source + ": checkpoint of " + tag_ + ": " + e.what());
  }
  // The snapshots that later measurements compare with: start (the packing) and stop.
  {
    const Simulation s0 = startSim();
    snaps_.front().particles = s0.particles();
    snaps_.front().contacts = s0.contacts();
  }
  if (relaxing) {
    keptStop_.push_back(resume.kept[0]);
    Simulation s1(sceneFor(cfg_));
    try {
      s1.loadState(keptStop_[0]);
    } catch (const std::invalid_argument& e) {
      throw StateFileError(resume.source + ": checkpoint of " + tag_ + ", stop snapshot: " + e.what());
    }
    snaps_.back().particles = s1.particles();
    snaps_.back().contacts = s1.contacts();
  }
}

}  // namespace

Schedule scheduleFor(const StudyConfig& cfg, double speed) {
  const double dt = cfg.model.dt;
  const double moveTime = cfg.sweep.move_time > 0 ? cfg.sweep.move_time : cfg.sweep.move_distance / std::fabs(speed);
  // validate() bounds the steps (config_bounds.h); a config built in code that skipped it must
  // not have llround overflow into a one-step run reported as complete.
  if (!(moveTime / dt <= 9e18)) throw StudyError("the wall movement of " + std::to_string(moveTime) +
                                                 " tau does not fit a step count at dt = " + std::to_string(dt));
  Schedule s;
  s.moveSteps = std::max<int64_t>(1, std::llround(moveTime / dt));
  for (double d : cfg.sweep.snapshot_distances) {
    const int64_t k = std::llround(d / std::fabs(speed) / dt);
    if (k > 0 && k < s.moveSteps) s.snapSteps.push_back(k);
    else if (k >= s.moveSteps) s.beyondMove.push_back(d);
  }
  std::sort(s.snapSteps.begin(), s.snapSteps.end());
  s.seriesSteps = std::max<int64_t>(1, std::llround(cfg.measure.series_interval / dt));
  return s;
}

WallRunResult assembleWallRun(const StudyConfig& cfg, double speed, const std::string& tag, int64_t moveSteps,
                              double relaxTime, bool settled, const std::vector<Snapshot>& snaps,
                              const std::vector<double>& beyondMove, SeriesResult series) {
  const Snapshot& start = snaps.front();
  const Snapshot& stop = snaps[snaps.size() - 2];
  const Snapshot& relaxed = snaps.back();
  WallRunResult run;
  run.label = speedLabel(speed);
  run.tag = tag;
  run.wallVelocity = speed;
  run.moveTime = moveSteps * cfg.model.dt;
  run.moveDistance = speed * moveSteps * cfg.model.dt;
  run.relaxTime = relaxTime;
  run.relaxedToThreshold = settled;
  for (const Snapshot& s : snaps) run.snapshots.push_back(s.measured);
  run.snapshotDistancesBeyondMove = beyondMove;
  run.displacements = {measureDisplacement(start, stop, "movement", cfg),
                       measureDisplacement(stop, relaxed, "relaxation", cfg)};
  run.series = std::move(series);
  return run;
}

int64_t relaxIntervalsAtMost(const StudyConfig& cfg, const Schedule& plan, double startTime) {
  const double dt = cfg.model.dt;
  double t = startTime;
  for (int64_t k = 0; k < plan.moveSteps; ++k) t += dt;
  const double relaxStart = t;
  int64_t intervals = 0;
  while (!(t - relaxStart >= cfg.sweep.relax_max_time)) {
    for (int64_t k = 0; k < plan.seriesSteps; ++k) t += dt;
    ++intervals;
  }
  return intervals;
}

std::string replicaPrefix(int k) { return k == 0 ? "" : "replica" + std::to_string(k) + "-"; }

std::string speedLabel(double speed) {
  char b[32];
  std::snprintf(b, sizeof b, "v_s=%+.3g", speed);
  return b;
}

WallRunOutcome runWall(const StudyConfig& cfg, const EngineState& packing, double speed, const std::string& runDir,
                       const std::string& tag, const RunControl& control, Checkpointer* checkpoints,
                       const PhaseResume* resume) {
  WallRun run(cfg, packing, speed, runDir, tag, control, checkpoints);
  if (resume)
    run.resumeFrom(*resume);
  else
    run.start();
  return run.run();
}

}  // namespace silodem::studies
