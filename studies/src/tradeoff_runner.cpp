#include "tradeoff_runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <thread>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/results/tradeoff_quantities.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/tradeoff_analysis.h"
#include "silodem/studies/tradeoff_recommendations.h"
#include "silodem/studies/tradeoff_sweeps.h"
#include "silodem/studies/wall_run.h"

namespace silodem::studies::detail {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The base packing moved by up to 1e-9 d per axis, grain by grain, with the k-th random nudge
// (k = 0: unchanged): runs from such packings differ only by the chaos of the grain dynamics.
EngineState nudged(const EngineState& st, int k) {
  if (k == 0) return st;
  EngineState out = st;
  std::mt19937_64 rng(1000003ull * static_cast<uint64_t>(k) + 7);
  std::uniform_real_distribution<double> u(-1e-9, 1e-9);
  for (size_t i = 0; i < out.particles.size(); ++i)
    if (!out.particles.immobile[i]) out.particles.pos[i] += Vec3{u(rng), u(rng), u(rng)};
  return out;
}

std::string modelKey(const StudyConfig& c) {
  const ContactParams& k = c.model.contact;
  std::ostringstream s;
  s.precision(17);
  s << int(k.law) << ' ' << k.kn << ' ' << k.kt << ' ' << k.gamma_n << ' ' << k.gamma_t << ' ' << c.model.dt;
  return s.str();
}

// What decides a run's outcome: the model, the scene and the packing it starts from.
std::string settingKey(const TradeoffSettingSpec& s) {
  const StudyConfig& c = s.cfg;
  std::ostringstream key;
  key.precision(17);
  key << modelKey(c) << ' ' << c.model.contact.mu << ' ' << c.model.contact.mu_wall << ' ' << c.model.skin << ' '
      << c.packing.n << ' ' << c.packing.radius << ' ' << c.packing.settle_threshold << ' ' << c.sweep.speeds[0]
      << ' ' << c.sweep.move_distance << ' ' << c.sweep.relax_threshold << ' ' << c.sweep.relax_max_time << ' '
      << c.packing.seed << ' ' << s.packingName << ' ' << c.threads;
  return key.str();
}

// What a replica keeps of its wall run (wall_run.h): the headline results and the extras.
void takeMeasurements(const WallRunOutcome& w, TradeoffReplica& rep) {
  rep.relaxedToThreshold = w.run.relaxedToThreshold;
  rep.relaxTime = w.run.relaxTime;
  double maxOverlap = 0;
  for (const SnapshotResult& snap : w.run.snapshots)
    if (std::isfinite(snap.maxOverlap)) maxOverlap = std::max(maxOverlap, snap.maxOverlap);
  const RunSummary& sum = w.summary;
  rep.results = {{"saturation_stress", finiteOrNoValue(sum.finalSaturationStress)},
                 {"min_saturation_stress", finiteOrNoValue(sum.minSaturationStress)},
                 {"janssen_l", finiteOrNoValue(sum.finalL)},
                 {"kappa", finiteOrNoValue(sum.finalKappa)},
                 {"height_change_percent", finiteOrNoValue(sum.heightChangePercent)},
                 {"max_overlap", maxOverlap},
                 {"initial_saturation_stress", finiteOrNoValue(sum.initialSaturationStress)},
                 {"final_apparent_mass", finiteOrNoValue(sum.finalApparentMass)}};
}

}  // namespace

EngineState restartedAtZero(EngineState st) {
  st.time = 0;
  st.programStart = 0;
  st.program = WallProgram();
  return st;
}

TradeoffRunner::TradeoffRunner(const StudyConfig& cfg, const json& cfgJson, const StudyOptions& opt,
                               const CheckpointData* from)
    : cfg_(cfg),
      t_(cfg.tradeoff),
      cfgJson_(cfgJson),
      opt_(opt),
      cp_(checkpointPath(opt.outDir), cfg.checkpoint_interval, opt.control.stopRequested) {
  if (opt.outDir.empty()) throw StudyError("tradeoff: no output folder given");
  fs::create_directories(opt.outDir + "/runs/snapshots");
  cache_ = opt.packingCache.empty() ? opt.outDir + "/packings" : opt.packingCache;
  startTime_ = isoNow();
  cp_.beforeWrite = [this](json& st) { st["wall_seconds"] = exactNumber(sessionSeconds()); };
  if (!from) return;
  const std::string& source = cp_.path();
  try {
    const json& st = from->header.at("study");
    const json& finished = st.at("finished_replicas");
    for (size_t k = 0; k < finished.size(); ++k) {
      TradeoffReplica rep = readingPart("finished_replicas[" + std::to_string(k) + "]",
                                        [&] { return tradeoffReplicaFromJson(finished.at(k)); });
      done_[rep.key] = std::move(rep);
    }
    secondsBefore_ = readExactNumber(st.at("wall_seconds"));
    resumes_ = st.at("resumes").get<int>() + 1;
    startTime_ = st.at("start_time").get<std::string>();
  } catch (const ResultFormatError& e) {
    throw StateFileError(source + ": not a valid silodem checkpoint: the tradeoff's progress: " + e.what());
  } catch (const json::exception& e) {
    throw StateFileError(source + ": not a valid silodem checkpoint: the tradeoff's progress is incomplete: " +
                         e.what());
  }
}

double TradeoffRunner::sessionSeconds() const { return secondsBefore_ + since(t0_); }

StudyConfig TradeoffRunner::baseConfig() const {
  StudyConfig c = cfg_;
  c.packing.n = t_.n;
  c.packing.radius = t_.radius;
  c.packing.settle_threshold = t_.settle_threshold;
  c.sweep.speeds = {t_.wall_speed};
  c.sweep.move_distance = t_.move_distance;
  c.sweep.move_time = 0;
  c.sweep.snapshot_distances = {0.3 * t_.move_distance};
  c.sweep.relax_threshold = t_.settle_threshold;
  c.sweep.relax_max_time = t_.relax_max_time;
  return c;
}

RunControl TradeoffRunner::sub(const std::string& what) const {
  RunControl r = opt_.control;
  if (r.progress) {
    auto outer = r.progress;
    r.progress = [outer, what](const Progress& p) {
      Progress q = p;
      q.phase = "tradeoff " + what + ": " + p.phase;
      outer(q);
    };
  }
  return r;
}

// The checkpoint holds what the runs so far were; the pours and wall runs write it too (with
// their own phase) when it falls due within them or a stop is asked, and a resumed session
// starts such a pour or run again from its beginning.
void TradeoffRunner::setStudy() {
  json finished = json::array();
  for (const auto& [key, rep] : done_) finished.push_back(toJson(rep));
  cp_.study = {{"config", cfgJson_},
               {"packing_cache", fs::absolute(cache_).string()},
               {"app", opt_.appData},
               {"finished_replicas", std::move(finished)},
               {"resumes", resumes_},
               {"start_time", startTime_},
               {"wall_seconds", exactNumber(sessionSeconds())}};
}

void TradeoffRunner::checkpoint() {
  setStudy();
  cp_.write({{"tag", "between"}});
}

EngineState TradeoffRunner::packing(const StudyConfig& c, const std::string& name, TradeoffPacking* info,
                                    double* seconds) {
  std::optional<PourInfo> pour;
  setStudy();
  const std::string path = ensurePacking(c, toJson(c), cache_, sub(name), &pour, &cp_);
  json header;
  EngineState st = loadStateFile(path, header);
  *seconds = pour ? pour->wallSeconds : 0.0;
  *info = TradeoffPacking{name, fs::absolute(path).string(), static_cast<int64_t>(st.particles.size()), pour, {}, {}};
  return st;
}

Restitution TradeoffRunner::restitutionFor(const StudyConfig& c) {
  const std::string key = modelKey(c);
  auto it = restitution_.find(key);
  if (it != restitution_.end()) return it->second;
  return restitution_[key] = measuredRestitution(c.model.contact, c.model.dt);
}

double TradeoffRunner::driftFor(const StudyConfig& c, const EngineState& packing) {
  const std::string key = modelKey(c);
  auto it = drift_.find(key);
  if (it != drift_.end()) return it->second;
  return drift_[key] = energyDrift(packing, sceneFor(c));
}

// One run of a setting from its packing with the given nudge: the cost and the results. A stop
// asked for within it comes through the checkpoint its phase writes, as StopRequested.
TradeoffReplica TradeoffRunner::runReplica(const TradeoffSettingSpec& s, int nudge, const std::string& tag) {
  const StudyConfig& c = s.cfg;
  TradeoffReplica rep;
  rep.nudge = nudge;
  std::fprintf(stderr, "tradeoff: %s = %s, replica %d ...\n", s.sweep.c_str(), formatNumber(s.value, 3).c_str(), nudge);
  try {
    const auto t0 = Clock::now();
    int64_t steps = 0;
    EngineState start = nudged(*s.packing, nudge);
    if (s.resettle) {
      // The packing was made stiffer: let it find the overlaps of this model first.
      Simulation sim(sceneFor(c));
      sim.setMaxOverlapAllowed(c.model.max_overlap);
      sim.loadState(start);
      NumericalError err;
      const double t = sim.time();
      const bool ok = settle(sim, c.packing.settle_threshold, c.packing.settle_max_time,
                             std::max<int64_t>(1, std::llround(0.2 / c.model.dt)), &err);
      if (!ok && sim.time() - t < c.packing.settle_max_time) throw NumericalFailure("resettle: " + err.message());
      rep.resettle = TradeoffResettle{ok, sim.time() - t};
      steps += std::llround((sim.time() - t) / c.model.dt) * static_cast<int64_t>(sim.particles().size());
      start = restartedAtZero(sim.saveState());
    }
    const WallRunOutcome w = runWall(c, start, c.sweep.speeds[0], opt_.outDir + "/runs", tag,
                                     sub(s.sweep + "=" + formatNumber(s.value, 3) + " #" + std::to_string(nudge)),
                                     &cp_);
    rep.status = "ok";
    rep.wallSeconds = since(t0);
    rep.particleSteps = steps + w.particleSteps;
    takeMeasurements(w, rep);
  } catch (const NumericalFailure& f) {
    rep.status = std::string("numerical failure: ") + f.what();
  } catch (const StudyError& f) {
    rep.status = std::string("failed: ") + f.what();
  }
  return rep;
}

TradeoffRun TradeoffRunner::runSetting(const TradeoffSettingSpec& s) {
  const StudyConfig& c = s.cfg;
  TradeoffRun run;
  run.sweep = s.sweep;
  run.value = s.value;
  const TradeoffSweepDef* sweep = tradeoffSweep(s.sweep);
  run.unit = sweep ? sweep->unit : "";
  run.tag = s.tag;
  TradeoffSetting setting;
  setting.model = {c.model.dt, c.model.contact.kn, c.model.contact.kt, c.model.contact.gamma_n, c.model.skin};
  setting.scene = {c.packing.n,          c.packing.radius,           c.sweep.speeds.at(0),
                   c.sweep.move_distance, c.packing.settle_threshold, c.sweep.relax_threshold};
  setting.packingSeconds = s.packingSeconds;
  setting.packingShared = s.packingShared;
  run.setting = setting;
  const std::string key = settingKey(s);
  const std::string firstKey = key + " " + std::to_string(s.firstNudge);
  auto first = firstTag_.find(firstKey);
  if (first != firstTag_.end()) run.sameRunAs = first->second;  // the base value of a sweep
  else firstTag_[firstKey] = s.tag;

  // The replicas, each run once (or taken from an interrupted session).
  for (int k = 0; k < s.replicas; ++k) {
    const int nudge = s.firstNudge + k;
    const std::string rkey = key + " nudge " + std::to_string(nudge);
    auto hit = done_.find(rkey);
    if (hit == done_.end()) {
      TradeoffReplica rep = runReplica(s, nudge, s.tag + (s.replicas > 1 ? "_r" + std::to_string(k) : ""));
      rep.key = rkey;
      hit = done_.emplace(rkey, std::move(rep)).first;
      checkpoint();
    }
    run.replicas.push_back(hit->second);
  }
  summariseReplicas(run);
  if (!run.ok()) return run;
  // Properties of the model and dt alone: measured once, without chaos.
  const Restitution r = restitutionFor(c);
  run.results["restitution"] = finiteOrNoValue(r.mean);
  run.restitutionMin = r.min;
  run.restitutionMax = r.max;
  run.results["energy_drift"] = finiteOrNoValue(driftFor(c, *s.packing));
  run.resultsSem["restitution"] = 0;
  run.resultsSem["energy_drift"] = 0;
  return run;
}

void TradeoffRunner::add(TradeoffRun run) {
  runs_.push_back(std::move(run));
  writeResult(false);
}

void TradeoffRunner::record(const TradeoffSettingSpec& s, bool reference, bool isBase) {
  TradeoffRun run = runSetting(s);
  run.reference = reference;
  run.isBase = isBase;
  add(std::move(run));
}

void TradeoffRunner::recordPackingFailure(const std::string& sweep, double value, const std::string& tag,
                                          bool reference, const std::string& why) {
  TradeoffRun run;
  run.sweep = sweep;
  run.value = value;
  const TradeoffSweepDef* def = tradeoffSweep(sweep);
  run.unit = def ? def->unit : "";
  run.tag = tag;
  run.reference = reference;
  run.status = "packing failed: " + why;
  add(std::move(run));
}

TradeoffResult TradeoffRunner::result(bool complete) const {
  TradeoffResult r;
  r.preset = cfg_.preset;
  r.config = cfgJson_;
  r.complete = complete;
  ProvenanceResult& p = r.provenance;
  p.version = opt_.provenance.version;
  p.commit = opt_.provenance.commit;
  p.buildType = opt_.provenance.buildType;
  p.threads = cfg_.threads;
  p.startTime = startTime_;
  p.endTime = isoNow();
  p.wallSeconds = sessionSeconds();
  p.resumes = resumes_;
  // What the grid cost: each replica run once (repeated settings share them) and each pour.
  for (const auto& [key, rep] : done_) p.particleSteps += rep.particleSteps;
  for (const TradeoffPacking& k : packings_) p.particleSteps += k.pour ? k.pour->particleSteps : 0;
  p.particleStepsPerSecond = p.wallSeconds > 0 ? p.particleSteps / p.wallSeconds : 0.0;
  r.machine = {static_cast<int64_t>(std::thread::hardware_concurrency()), cfg_.threads};
  const StudyConfig c = baseConfig();
  r.base = {c.packing.n,          c.packing.radius,   c.model.dt,       c.model.contact.kn,
            c.model.contact.gamma_n, c.model.skin,    t_.wall_speed,    t_.move_distance,
            t_.settle_threshold,  t_.relax_max_time,  t_.replicas,      c.packing.seed};
  for (const TradeoffQuantityDef& q : tradeoffQuantities())
    r.quantities.push_back({q.key, q.unit, q.label, q.raw ? kErrorIsValue : kErrorIsRelative, q.perR});
  r.packings = packings_;
  r.runs = runs_;
  analyseTradeoff(r);
  r.recommendations = tradeoffRecommendations(r, t_.tolerances);
  return r;
}

void TradeoffRunner::write(const TradeoffResult& r) const {
  writeFileAtomic(opt_.outDir + "/result.json", toJson(r).dump(1) + "\n");
}

void TradeoffRunner::writeResult(bool complete) const { write(result(complete)); }

TradeoffResult TradeoffRunner::finish() {
  const TradeoffResult r = result(true);
  write(r);
  std::error_code ec;
  fs::remove(cp_.path(), ec);
  return r;
}

}  // namespace silodem::studies::detail
