#include "silodem/studies/tradeoff.h"

#include "silodem/studies/folder_lock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/pour.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/wall_run.h"

namespace silodem::studies {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }


std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// The headline results. `perR`: divided by R before comparing across system sizes (they scale
// with R at a fixed aspect: sigma_sat = rho g l and l = R / (2 mu_w kappa)). `raw`: the value is
// its own error (the reference has none to speak of). `model`: a property of the contact model
// and dt alone, measured apart from the run, so without chaos: it has no noise floor.
struct QuantityDef {
  const char* key;
  const char* unit;
  const char* label;
  bool perR;
  bool raw;
  bool model;
};
const QuantityDef kQuantities[] = {
    {"saturation_stress", "mg/d^2", "saturation stress after relaxation", true, false, false},
    {"min_saturation_stress", "mg/d^2", "minimum saturation stress while moving", true, false, false},
    {"janssen_l", "d", "Janssen l after relaxation", true, false, false},
    {"kappa", "1", "kappa after relaxation", false, false, false},
    {"height_change_percent", "%", "height change", false, false, false},
    {"max_overlap", "d", "maximum overlap", true, false, false},
    {"restitution", "1", "restitution (worst impact phase)", false, false, true},
    {"energy_drift", "1", "energy drift", false, true, true},
};

// Sweeps: how a value is named and which direction is "more accurate".
struct SweepDef {
  const char* name;
  const char* unit;
  const char* phrase;    // for recommendations
  bool accurateIsSmall;  // dt, settle threshold, speed: smaller is more accurate
};
const SweepDef kSweeps[] = {
    {"dt", "tau", "dt", true},
    {"kn", "mg/d", "k_n", false},
    {"skin", "d", "skin", true},
    {"settle_threshold", "mgd", "settle threshold", true},
    {"size", "1", "N", false},
    {"wall_speed", "d/tau", "v_s", true},
};
const SweepDef* sweepDef(const std::string& name) {
  for (const SweepDef& s : kSweeps)
    if (name == s.name) return &s;
  return nullptr;
}

// Head-on collision of two equal spheres at 1 d/tau, averaged over 16 impact phases (where
// within a step the surfaces meet): the restitution this model actually produces.
struct Restitution {
  double mean = kNaN, min = kNaN, max = kNaN;  // over the impact phases
};
Restitution measuredRestitution(const ContactParams& contact, double dt) {
  SceneConfig c;
  c.cylinderRadius = 0;
  c.hasFloor = false;
  c.gravity = {0, 0, 0};
  c.dt = dt;
  c.contact = contact;
  c.contact.mu = 0;  // head on: friction plays no part
  const int phases = 16;
  Restitution r{0, 1e300, -1e300};
  for (int k = 0; k < phases; ++k) {
    Simulation sim(c);
    sim.setMaxOverlapAllowed(0.5);
    const double gap = 0.01 + 0.5 * (k + 0.5) / phases * dt;
    sim.addParticle({-0.5 - gap, 0, 0}, 0.5, 1, false, {0.5, 0, 0});
    sim.addParticle({0.5 + gap, 0, 0}, 0.5, 1, false, {-0.5, 0, 0});
    bool in = false;
    for (int s = 0; s < 1000000; ++s) {
      if (!sim.step(1)) return {};
      const auto& p = sim.particles();
      const bool touching = p.pos[1].x - p.pos[0].x < 1.0;
      if (touching) in = true;
      else if (in) break;
    }
    const double e = sim.particles().vel[1].x - sim.particles().vel[0].x;
    r.mean += e / phases;
    r.min = std::min(r.min, e);
    r.max = std::max(r.max, e);
  }
  return r;
}

// Integration error of the model at this dt: the packing with dissipation and friction off,
// grains given random velocities (rms 0.1 d/tau per component), run for 0.5 tau; the drift is
// |E(end) - E(0)| / E_kin(0), E = kinetic + potential + elastic.
double energyDrift(const EngineState& packing, SceneConfig scene) {
  scene.contact.gamma_n = scene.contact.gamma_t = 0;
  scene.contact.mu = scene.contact.mu_wall = 0;
  scene.threads = 1;
  Simulation sim(scene);
  sim.setMaxOverlapAllowed(0.5);
  EngineState st = packing;
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(0, 0.1);
  for (size_t i = 0; i < st.particles.size(); ++i) {
    if (st.particles.immobile[i]) continue;
    st.particles.vel[i] = {g(rng), g(rng), g(rng)};
    st.particles.omega[i] = {};
  }
  sim.loadState(st);
  if (!sim.step(0)) return kNaN;  // builds the list, so that elasticEnergy() sees the contacts
  auto total = [&] {
    const Observables o = sim.observe();
    return o.kineticTranslational + o.kineticRotational + sim.potentialEnergy() + sim.elasticEnergy();
  };
  const double ke0 = sim.observe().kineticTranslational, e0 = total();
  if (!sim.step(std::max<int64_t>(1, std::llround(0.5 / scene.dt)))) return kNaN;
  return std::fabs(total() - e0) / ke0;
}

EngineState restartedAtZero(EngineState st) {
  st.time = 0;
  st.programStart = 0;
  st.program = WallProgram();
  return st;
}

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

// One point of the grid.
struct Setting {
  std::string sweep;
  double value = 0;
  StudyConfig cfg;          // the full config the run uses
  const EngineState* packing = nullptr;
  std::string packingName;  // identifies the packing among runs (with the config: the run)
  double packingSeconds = 0;
  bool packingShared = true;  // the packing is the base packing (its cost not the run's)
  bool resettle = false;      // settle again under this model before moving the wall
  int replicas = 1;           // runs, from nudges firstNudge, firstNudge + 1, ...
  int firstNudge = 0;
  std::string tag;
};

double valueOf(const json& run, const char* key) {
  if (!run.contains("results") || !run["results"].contains(key)) return kNaN;
  const json& v = run["results"][key]["value"];
  return v.is_null() ? kNaN : v.get<double>();
}

json numberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

class Runner {
 public:
  Runner(const StudyConfig& cfg, const json& cfgJson, const StudyOptions& opt, const json* previous)
      : cfg_(cfg), t_(cfg.tradeoff), cfgJson_(cfgJson), opt_(opt) {
    namespace fs = std::filesystem;
    if (opt.outDir.empty()) throw StudyError("tradeoff: no output folder given");
    fs::create_directories(opt.outDir + "/runs/snapshots");
    cache_ = opt.packingCache.empty() ? opt.outDir + "/packings" : opt.packingCache;
    startTime_ = isoNow();
    // Replica runs of an interrupted session of the same config are taken as they are.
    if (previous && previous->contains("runs"))
      for (const json& r : (*previous)["runs"])
        for (const json& rep : r.value("replicas", json::array()))
          if (rep.contains("key") && rep.value("status", "") != "") done_[rep["key"].get<std::string>()] = rep;
    if (previous && previous->contains("provenance")) {
      const json& p = (*previous)["provenance"];
      secondsBefore_ = p.contains("wall_seconds") ? p["wall_seconds"].value("value", 0.0) : 0.0;
      resumes_ = p.value("resumes", 0) + 1;
      startTime_ = p.value("start_time", startTime_);
    }
  }

  json run();

 private:
  StudyConfig baseConfig() const;
  RunControl sub(const std::string& what) const;
  void checkStop();
  [[noreturn]] void stopped();
  EngineState packingFor(const StudyConfig& c, const std::string& what, json* info, double* seconds);
  json runReplica(const Setting& s, int nudge, const std::string& tag);
  json runSetting(const Setting& s);
  Restitution restitutionFor(const StudyConfig& c);
  double driftFor(const StudyConfig& c, const EngineState& packing);
  void add(json entry);
  json assemble(bool complete) const;
  void write(bool complete) const;

  const StudyConfig& cfg_;
  const TradeoffConfig& t_;
  const json& cfgJson_;
  const StudyOptions& opt_;
  std::string cache_;
  std::string startTime_;
  double secondsBefore_ = 0;
  int resumes_ = 0;
  Clock::time_point t0_ = Clock::now();
  json runs_ = json::array();
  json packings_ = json::array();
  std::map<std::string, json> done_;          // replica runs by key (this session's and resumed)
  std::map<std::string, std::string> firstTag_;  // setting key -> tag of the first run of it
  std::map<std::string, Restitution> restitution_;
  std::map<std::string, double> drift_;
};

StudyConfig Runner::baseConfig() const {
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

RunControl Runner::sub(const std::string& what) const {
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

void Runner::checkStop() {
  if (opt_.control.stopRequested && opt_.control.stopRequested()) stopped();
}

// A stop inside a pour or a run comes through the phase's checkpointer, which wrote a state
// nobody resumes from (the tradeoff continues run by run): it goes, and result.json is written
// so that `silodem resume` finds what was done.
void Runner::stopped() {
  std::error_code ec;
  std::filesystem::remove(opt_.outDir + "/runs/stop.state", ec);
  write(false);
  throw StopRequested("the tradeoff runs done so far are in " + opt_.outDir + "/result.json");
}

// A packing from the shared cache (poured and saved there when missing): a resumed or repeated
// tradeoff pours nothing twice.
EngineState Runner::packingFor(const StudyConfig& c, const std::string& what, json* info, double* seconds) {
  std::optional<PourInfo> pour;
  // A stop inside the pour is honoured at its next poll; no pour checkpoint is kept (the
  // resumed study pours again).
  Checkpointer stopper(opt_.outDir + "/runs/stop.state", 1e300, opt_.control.stopRequested);
  std::string path;
  try {
    path = ensurePacking(c, toJson(c), cache_, sub(what), &pour, &stopper);
  } catch (const StopRequested&) {
    stopped();
  }
  json header;
  EngineState st = loadStateFile(path, header);
  *seconds = pour ? pour->wallSeconds : 0.0;
  if (info) {
    *info = {{"name", what}, {"file", std::filesystem::absolute(path).string()}, {"particles", st.particles.size()},
             {"pour", pour ? toJson(*pour) : json::object()}};
  }
  return st;
}

std::string modelKey(const StudyConfig& c) {
  const ContactParams& k = c.model.contact;
  std::ostringstream s;
  s.precision(17);
  s << int(k.law) << ' ' << k.kn << ' ' << k.kt << ' ' << k.gamma_n << ' ' << k.gamma_t << ' ' << c.model.dt;
  return s.str();
}

// What decides a run's outcome: the model, the scene and the packing it starts from.
std::string settingKey(const Setting& s) {
  const StudyConfig& c = s.cfg;
  std::ostringstream key;
  key.precision(17);
  key << modelKey(c) << ' ' << c.model.contact.mu << ' ' << c.model.contact.mu_wall << ' ' << c.model.skin << ' '
      << c.packing.n << ' ' << c.packing.radius << ' ' << c.packing.settle_threshold << ' ' << c.sweep.speeds[0]
      << ' ' << c.sweep.move_distance << ' ' << c.sweep.relax_threshold << ' ' << c.sweep.relax_max_time << ' '
      << c.packing.seed << ' ' << s.packingName << ' ' << c.threads;
  return key.str();
}

Restitution Runner::restitutionFor(const StudyConfig& c) {
  const std::string key = modelKey(c);
  auto it = restitution_.find(key);
  if (it != restitution_.end()) return it->second;
  return restitution_[key] = measuredRestitution(c.model.contact, c.model.dt);
}

double Runner::driftFor(const StudyConfig& c, const EngineState& packing) {
  const std::string key = modelKey(c);
  auto it = drift_.find(key);
  if (it != drift_.end()) return it->second;
  return drift_[key] = energyDrift(packing, sceneFor(c));
}

// One run of a setting from its packing with the given nudge: the cost and the results.
json Runner::runReplica(const Setting& s, int nudge, const std::string& tag) {
  const StudyConfig& c = s.cfg;
  json rep;
  rep["nudge"] = nudge;
  std::fprintf(stderr, "tradeoff: %s = %s, replica %d ...\n", s.sweep.c_str(), num(s.value).c_str(), nudge);
  Checkpointer stopper(opt_.outDir + "/runs/stop.state", 1e300, opt_.control.stopRequested);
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
      rep["resettle"] = {{"settled", ok}, {"time", quantity(sim.time() - t, "tau")}};
      steps += std::llround((sim.time() - t) / c.model.dt) * static_cast<int64_t>(sim.particles().size());
      start = restartedAtZero(sim.saveState());
    }
    const WallRunOutcome w = runWall(c, start, c.sweep.speeds[0], opt_.outDir + "/runs", tag,
                                     sub(s.sweep + "=" + num(s.value) + " #" + std::to_string(nudge)), &stopper);
    const double secs = since(t0);
    steps += w.particleSteps;
    rep["status"] = "ok";
    rep["wall_seconds"] = secs;
    rep["particle_steps"] = steps;
    rep["relaxed_to_threshold"] = w.run.relaxedToThreshold;
    rep["relax_time"] = quantity(w.run.relaxTime, "tau");
    const RunSummary& sum = w.summary;
    double maxOverlap = 0;
    for (const SnapshotResult& snap : w.run.snapshots)
      if (std::isfinite(snap.maxOverlap)) maxOverlap = std::max(maxOverlap, snap.maxOverlap);
    json& r = rep["results"];
    r["saturation_stress"] = numberOrNull(sum.finalSaturationStress);
    r["min_saturation_stress"] = numberOrNull(sum.minSaturationStress);
    r["janssen_l"] = numberOrNull(sum.finalL);
    r["kappa"] = numberOrNull(sum.finalKappa);
    r["height_change_percent"] = numberOrNull(sum.heightChangePercent);
    r["max_overlap"] = numberOrNull(maxOverlap);
    r["initial_saturation_stress"] = numberOrNull(sum.initialSaturationStress);
    r["final_apparent_mass"] = numberOrNull(sum.finalApparentMass);
  } catch (const StopRequested&) {
    stopped();
  } catch (const NumericalFailure& f) {
    rep["status"] = std::string("numerical failure: ") + f.what();
  } catch (const StudyError& f) {
    rep["status"] = std::string("failed: ") + f.what();
  }
  return rep;
}

const char* unitOf(const std::string& key) {
  for (const QuantityDef& q : kQuantities)
    if (key == q.key) return q.unit;
  if (key == "initial_saturation_stress") return "mg/d^2";
  return "1";
}

json Runner::runSetting(const Setting& s) {
  json e;
  e["sweep"] = s.sweep;
  e["value"] = s.value;
  e["unit"] = sweepDef(s.sweep) ? sweepDef(s.sweep)->unit : "";
  e["tag"] = s.tag;
  const StudyConfig& c = s.cfg;
  e["model"] = {{"dt", quantity(c.model.dt, "tau")},       {"kn", quantity(c.model.contact.kn, "mg/d")},
                {"kt", quantity(c.model.contact.kt, "mg/d")}, {"gamma_n", quantity(c.model.contact.gamma_n, "sqrt(g/d)")},
                {"skin", quantity(c.model.skin, "d")}};
  e["scene"] = {{"n", c.packing.n},
                {"radius", quantity(c.packing.radius, "d")},
                {"wall_speed", quantity(c.sweep.speeds.at(0), "d/tau")},
                {"move_distance", quantity(c.sweep.move_distance, "d")},
                {"settle_threshold", quantity(c.packing.settle_threshold, "mgd")},
                {"relax_threshold", quantity(c.sweep.relax_threshold, "mgd")}};
  e["packing_seconds"] = quantity(s.packingSeconds, "s");
  e["packing_shared"] = s.packingShared;
  const std::string key = settingKey(s);
  auto first = firstTag_.find(key + " " + std::to_string(s.firstNudge));
  if (first != firstTag_.end()) e["same_run_as"] = first->second;  // the base value of a sweep
  else firstTag_[key + " " + std::to_string(s.firstNudge)] = s.tag;

  // The replicas, each run once (or taken from an interrupted session).
  json reps = json::array();
  for (int k = 0; k < s.replicas; ++k) {
    const int nudge = s.firstNudge + k;
    const std::string rkey = key + " nudge " + std::to_string(nudge);
    auto hit = done_.find(rkey);
    json rep;
    if (hit != done_.end()) {
      rep = hit->second;
    } else {
      checkStop();
      rep = runReplica(s, nudge, s.tag + (s.replicas > 1 ? "_r" + std::to_string(k) : ""));
      rep["key"] = rkey;
      done_[rkey] = rep;
    }
    reps.push_back(rep);
  }
  e["replicas"] = reps;

  std::string status = "ok";
  for (const json& r : reps)
    if (r["status"] != "ok") { status = r["status"]; break; }
  e["status"] = status;
  if (status != "ok") return e;
  double secs = 0;
  int64_t steps = 0;
  for (const json& r : reps) {
    secs += r["wall_seconds"].get<double>();
    steps += r["particle_steps"].get<int64_t>();
  }
  const double m = static_cast<double>(reps.size());
  e["wall_seconds"] = quantity(secs / m, "s");  // per run: what one run of this setting costs
  e["particle_steps"] = static_cast<int64_t>(std::llround(steps / m));
  e["particle_steps_per_second"] = quantity(steps / std::max(secs, 1e-9), "1/s");
  e["relaxed_to_threshold"] = reps[0]["relaxed_to_threshold"];
  // The mean over replicas, and its standard error where there are several.
  json& res = e["results"];
  json& sem = e["results_sem"];
  for (auto it = reps[0]["results"].begin(); it != reps[0]["results"].end(); ++it) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const json& r : reps) {
      const json& v = r["results"][it.key()];
      if (v.is_null()) continue;
      sum += v.get<double>();
      sum2 += v.get<double>() * v.get<double>();
      ++n;
    }
    // A quantity is only as good as its worst replica: one that failed to fit voids the mean.
    const double mean = n == static_cast<int>(reps.size()) ? sum / n : kNaN;
    res[it.key()] = quantity(mean, unitOf(it.key()));
    sem[it.key()] = numberOrNull(n > 1 && std::isfinite(mean)
                                     ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) / n)
                                     : kNaN);
  }
  // Properties of the model and dt alone: measured once, without chaos.
  const Restitution r = restitutionFor(c);
  res["restitution"] = quantity(r.mean, "1");
  // A single impact's restitution depends on where within a step it begins: the spread over
  // 16 phases is what one collision may get.
  res["restitution_phase_range"] = quantities(std::vector<double>{r.min, r.max}, "1");
  res["energy_drift"] = quantity(driftFor(c, *s.packing), "1");
  sem["restitution"] = 0;
  sem["energy_drift"] = 0;
  return e;
}

void Runner::add(json entry) {
  runs_.push_back(std::move(entry));
  write(false);
}

double normalised(const json& run, const QuantityDef& q, bool bySize, double v) {
  if (bySize && q.perR) v /= run["scene"]["radius"]["value"].get<double>();
  return v;
}

double semOf(const json& run, const char* key) {
  if (!run.contains("results_sem") || !run["results_sem"].contains(key) || run["results_sem"][key].is_null()) return kNaN;
  return run["results_sem"][key].get<double>();
}

// The standard error of the mean difference between paired replicas (same nudge index) of two
// runs; NaN unless both have the same, several, nudges and every value.
double pairedSem(const json& a, const json& b, const QuantityDef& q, bool bySize) {
  if (q.model || !a.contains("replicas") || !b.contains("replicas")) return kNaN;
  const json& ra = a["replicas"];
  const json& rb = b["replicas"];
  if (ra.size() != rb.size() || ra.size() < 2) return kNaN;
  std::vector<double> d;
  for (size_t k = 0; k < ra.size(); ++k) {
    if (ra[k].value("nudge", -1) != rb[k].value("nudge", -2)) return kNaN;
    if (!ra[k].contains("results") || !rb[k].contains("results")) return kNaN;
    const json& x = ra[k]["results"].value(q.key, json());
    const json& y = rb[k]["results"].value(q.key, json());
    if (!x.is_number() || !y.is_number()) return kNaN;
    d.push_back(normalised(a, q, bySize, x.get<double>()) - normalised(b, q, bySize, y.get<double>()));
  }
  double mean = 0, var = 0;
  for (double x : d) mean += x / d.size();
  for (double x : d) var += (x - mean) * (x - mean) / (d.size() - 1);
  return std::sqrt(var / d.size());
}

// Errors of every run relative to the reference of its sweep (the replicas' relative to the
// base run), and their one-sigma uncertainty from the replicas' standard errors.
void fillErrors(json& runs) {
  for (json& r : runs) {
    const std::string sweep = r["sweep"];
    const json* ref = nullptr;
    for (const json& c : runs)
      if (sweep == "replica" ? c.value("is_base", false) : (c["sweep"] == sweep && c.value("reference", false)))
        ref = &c;
    json err = json::object(), unc = json::object();
    if (ref && r["status"] == "ok" && (*ref)["status"] == "ok") {
      const bool bySize = sweep == "size";
      for (const QuantityDef& q : kQuantities) {
        const double v = normalised(r, q, bySize, valueOf(r, q.key)), v0 = normalised(*ref, q, bySize, valueOf(*ref, q.key));
        double e = q.raw ? std::fabs(v) : std::fabs(v - v0) / std::fabs(v0);
        if (std::string(q.key) == "restitution" && r["results"].contains("restitution_phase_range")) {
          // What one impact may get: the worst phase, against the reference's mean.
          const json& range = r["results"]["restitution_phase_range"]["values"];
          if (!range[0].is_null() && !range[1].is_null())
            e = std::max(std::fabs(range[0].get<double>() - v0), std::fabs(range[1].get<double>() - v0)) / std::fabs(v0);
        }
        err[q.key] = numberOrNull(e);
        const double s = normalised(r, q, bySize, semOf(r, q.key)), s0 = normalised(*ref, q, bySize, semOf(*ref, q.key));
        double u = q.raw ? s : std::sqrt(s * s + s0 * s0) / std::fabs(v0);
        // Replicas with the same nudges are pairs: the spread of their differences is what the
        // comparison is uncertain by (zero where a setting changes nothing, such as the skin,
        // and for the reference against itself).
        const double paired = q.raw ? kNaN : pairedSem(r, *ref, q, bySize);
        if (std::isfinite(paired)) u = paired / std::fabs(v0);
        if (q.model) u = 0;
        unc[q.key] = numberOrNull(u);
      }
    }
    r["errors"] = err;
    r["error_uncertainty"] = unc;
    r["errors_relative_to"] = ref ? (*ref)["tag"] : json(nullptr);
  }
}

// Single runs (replicas = 1) have no standard error: their uncertainty is the noise of one run,
// the root mean square of the nudged replicas' errors (plus another seed's for the size sweep,
// whose runs come from different pours). An error of exactly 0 (the reference itself, a skin)
// is an identical result and stays exact.
void noiseUncertainty(json& runs, const json& floor) {
  for (json& r : runs) {
    if (r["sweep"] == "replica" || !r.contains("errors") || r["errors"].empty()) continue;
    for (const QuantityDef& q : kQuantities) {
      if (q.model || r["errors"][q.key].is_null()) continue;
      const bool identical = r["errors"][q.key].get<double>() == 0;
      double u = floor["nudged_rms"].value(q.key, kNaN);
      if (r["sweep"] == "size" && floor.contains("seed+1") && floor["seed+1"].contains(q.key) &&
          !floor["seed+1"][q.key].is_null()) {
        const double sd = floor["seed+1"][q.key].get<double>();
        u = std::sqrt(u * u + sd * sd);
      }
      r["error_uncertainty"][q.key] = identical ? json(0.0) : numberOrNull(u);
    }
  }
}

json paretoFronts(const json& runs) {
  json out = json::object();
  for (const QuantityDef& q : kQuantities) {
    struct P { double cost, err; std::string tag; };
    std::vector<P> pts;
    for (const json& r : runs) {
      if (r["sweep"] == "replica" || r["status"] != "ok" || r.contains("same_run_as")) continue;
      const json& e = r["errors"];
      // An error of exactly 0 is a run equal to its reference (the reference itself, a skin):
      // it says nothing about accuracy, and would end every front at no cost.
      if (!e.contains(q.key) || e[q.key].is_null() || e[q.key].get<double>() == 0) continue;
      pts.push_back({r["wall_seconds"]["value"].get<double>(), e[q.key].get<double>(), r["tag"]});
    }
    std::sort(pts.begin(), pts.end(), [](const P& a, const P& b) { return a.cost < b.cost; });
    json front = json::array();
    double best = std::numeric_limits<double>::infinity();
    for (const P& p : pts)
      if (p.err < best) {
        best = p.err;
        front.push_back({{"tag", p.tag}, {"wall_seconds", p.cost}, {"error", p.err}});
      }
    out[q.key] = front;
  }
  return out;
}

json Runner::assemble(bool complete) const {
  json out;
  out["schema_version"] = 1;
  out["study"] = "tradeoff";
  out["preset"] = cfg_.preset;
  out["config"] = cfgJson_;
  out["complete"] = complete;
  const double secs = secondsBefore_ + since(t0_);
  out["provenance"] = {{"version", opt_.provenance.version}, {"commit", opt_.provenance.commit},
                       {"build_type", opt_.provenance.buildType}, {"threads", cfg_.threads},
                       {"start_time", startTime_}, {"end_time", isoNow()},
                       {"wall_seconds", quantity(secs, "s")}, {"resumes", resumes_}};
  out["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}, {"threads", cfg_.threads}};
  const StudyConfig c = baseConfig();
  out["base"] = {{"n", c.packing.n},
                 {"radius", quantity(c.packing.radius, "d")},
                 {"dt", quantity(c.model.dt, "tau")},
                 {"kn", quantity(c.model.contact.kn, "mg/d")},
                 {"gamma_n", quantity(c.model.contact.gamma_n, "sqrt(g/d)")},
                 {"skin", quantity(c.model.skin, "d")},
                 {"wall_speed", quantity(t_.wall_speed, "d/tau")},
                 {"move_distance", quantity(t_.move_distance, "d")},
                 {"settle_threshold", quantity(t_.settle_threshold, "mgd")},
                 {"relax_max_time", quantity(t_.relax_max_time, "tau")},
                 {"replicas", t_.replicas},
                 {"seed", c.packing.seed}};
  json qs = json::array();
  for (const QuantityDef& q : kQuantities)
    qs.push_back({{"key", q.key}, {"unit", q.unit}, {"label", q.label},
                  {"error", q.raw ? "the value itself" : "|x - x_ref| / |x_ref|, x the mean over replicas"},
                  {"divided_by_R_in_size_sweep", q.perR}});
  out["quantities"] = qs;
  out["cost"] = "wall_seconds: one run (the mean over replicas) of the wall movement and relaxation (and the "
                "re-settling of a softer model); packing_seconds: the pour that made its packing (shared "
                "packings are made once); particle-steps count every particle, mobile and base";
  out["packings"] = packings_;
  json runs = runs_;
  fillErrors(runs);
  // The noise of one run: per nudged replica of the base (replicas = 1), or from the base
  // setting's own replicas; "nudged_max" is the largest single-run error, "nudged_rms" its rms.
  json floor = json::object(), nudgedMax = json::object(), nudgedRms = json::object();
  std::map<std::string, std::pair<double, int>> sq;
  auto note = [&](const char* key, double e) {
    if (!std::isfinite(e)) return;
    nudgedMax[key] = std::max(nudgedMax.value(key, 0.0), e);
    sq[key].first += e * e;
    sq[key].second += 1;
  };
  for (const json& r : runs) {
    if (r["sweep"] == "replica") {
      floor[r["tag"].get<std::string>()] = r["errors"];
      if (r["tag"].get<std::string>().find("nudged") == std::string::npos) continue;
      for (const QuantityDef& q : kQuantities)
        if (!q.model && r["errors"].contains(q.key) && !r["errors"][q.key].is_null())
          note(q.key, r["errors"][q.key].get<double>());
    } else if (r.value("is_base", false) && r["status"] == "ok" && r["replicas"].size() > 1) {
      const json& reps = r["replicas"];
      for (const QuantityDef& q : kQuantities) {
        if (q.model || reps[0]["results"][q.key].is_null()) continue;
        const double x0 = reps[0]["results"][q.key].get<double>();
        for (size_t k = 1; k < reps.size(); ++k)
          if (!reps[k]["results"][q.key].is_null())
            note(q.key, std::fabs(reps[k]["results"][q.key].get<double>() - x0) / std::fabs(x0));
      }
    }
  }
  for (const auto& [key, v] : sq) nudgedRms[key] = std::sqrt(v.first / v.second);
  floor["nudged_max"] = nudgedMax;
  floor["nudged_rms"] = nudgedRms;
  if (t_.replicas == 1) noiseUncertainty(runs, floor);
  out["runs"] = runs;
  out["noise_floor"] = floor;
  out["pareto"] = paretoFronts(runs);
  out["recommendations"] = tradeoffRecommendations(out, t_.tolerances);
  return out;
}

void Runner::write(bool complete) const {
  writeFileAtomic(opt_.outDir + "/result.json", assemble(complete).dump(1) + "\n");
}

std::vector<double> withValue(std::vector<double> v, double x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  return v;
}

json Runner::run() {
  const StudyConfig c0 = baseConfig();

  // The base packing, poured to the loosest threshold of the settle sweep and settled on to each
  // tighter one; the state at the base threshold is the base packing.
  std::vector<double> thresholds = withValue(t_.settle_thresholds, t_.settle_threshold);
  std::sort(thresholds.begin(), thresholds.end(), std::greater<double>());
  StudyConfig pc = c0;
  pc.packing.settle_threshold = thresholds.front();
  std::fprintf(stderr, "tradeoff: the base packing (N = %d, R = %g d)...\n", pc.packing.n, pc.packing.radius);
  json info;
  double pourSeconds = 0;
  std::map<double, EngineState> byThreshold;
  std::map<double, double> secondsTo;
  byThreshold[thresholds.front()] = packingFor(pc, "base", &info, &pourSeconds);
  secondsTo[thresholds.front()] = pourSeconds;
  {
    Simulation sim(sceneFor(pc));
    sim.setMaxOverlapAllowed(pc.model.max_overlap);
    sim.loadState(byThreshold[thresholds.front()]);
    double secs = pourSeconds;
    for (size_t k = 1; k < thresholds.size(); ++k) {
      const auto t0 = Clock::now();
      NumericalError err;
      if (!settle(sim, thresholds[k], pc.packing.settle_max_time, std::max<int64_t>(1, std::llround(0.2 / pc.model.dt)),
                  &err))
        throw StudyError("tradeoff: the base packing did not settle to " + num(thresholds[k]) + " mgd" +
                         (err.quantity.empty() ? "" : ": " + err.message()));
      secs += since(t0);
      byThreshold[thresholds[k]] = restartedAtZero(sim.saveState());
      secondsTo[thresholds[k]] = secs;
    }
  }
  info["settled_on_to"] = quantity(t_.settle_threshold, "mgd");
  info["settle_seconds"] = quantity(secondsTo.at(t_.settle_threshold) - pourSeconds, "s");
  packings_.push_back(info);
  const EngineState& basePacking = byThreshold.at(t_.settle_threshold);

  auto setting = [&](const std::string& sweep, double value, const StudyConfig& cfg, const EngineState* packing,
                     const std::string& packingName = "base") {
    Setting s;
    s.sweep = sweep;
    s.value = value;
    s.cfg = cfg;
    s.packing = packing;
    s.packingName = packingName;
    s.packingSeconds = secondsTo.at(t_.settle_threshold);
    s.replicas = t_.replicas;
    s.tag = sweep + "_" + num(value);
    return s;
  };
  auto record = [&](const Setting& s, bool reference, bool isBase) {
    json e = runSetting(s);
    e["reference"] = reference;
    e["is_base"] = isBase;
    add(std::move(e));
  };
  auto refOf = [](const std::vector<double>& v, bool small) {
    return small ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end());
  };

  // The base run first: every sweep's base value is this run.
  {
    Setting s = setting("base", 0, c0, &basePacking);
    s.tag = "base";
    record(s, false, true);
  }

  if (!t_.dts.empty()) {
    const std::vector<double> v = withValue(t_.dts, c0.model.dt);
    for (double dt : v) {
      StudyConfig c = c0;
      c.model.dt = dt;
      record(setting("dt", dt, c, &basePacking), dt == refOf(v, true), false);
    }
  }
  if (!t_.kns.empty()) {
    const std::vector<double> v = withValue(t_.kns, c0.model.contact.kn);
    for (double kn : v) {
      StudyConfig c = c0;
      const double f = kn / c0.model.contact.kn;
      c.model.contact.kn = kn;
      c.model.contact.kt = c0.model.contact.kt * f;
      c.model.contact.gamma_n = c0.model.contact.gamma_n * std::sqrt(f);
      c.model.contact.gamma_t = c0.model.contact.gamma_t * std::sqrt(f);
      c.model.dt = c0.model.dt / std::sqrt(f);
      Setting s = setting("kn", kn, c, &basePacking);
      s.resettle = kn != c0.model.contact.kn;
      record(s, kn == refOf(v, false), false);
    }
  }
  if (!t_.skins.empty()) {
    const std::vector<double> v = withValue(t_.skins, c0.model.skin);
    for (double skin : v) {
      StudyConfig c = c0;
      c.model.skin = skin;
      // Skin changes the cost only; the base skin is the reference.
      record(setting("skin", skin, c, &basePacking), skin == c0.model.skin, false);
    }
  }
  if (!t_.settle_thresholds.empty()) {
    for (double t : thresholds) {
      StudyConfig c = c0;
      c.packing.settle_threshold = t;
      c.sweep.relax_threshold = t;
      Setting s = setting("settle_threshold", t, c, &byThreshold.at(t),
                          t == t_.settle_threshold ? "base" : "settled_to_" + num(t));
      s.packingSeconds = secondsTo.at(t);
      s.packingShared = t == t_.settle_threshold;
      record(s, t == thresholds.back(), false);
    }
  }
  // Packings of other sizes, from the cache or poured as they are needed.
  std::map<int, EngineState> sized;
  if (!t_.sizes.empty()) {
    std::vector<int> v = t_.sizes;
    if (std::find(v.begin(), v.end(), t_.n) == v.end()) v.push_back(t_.n);
    const int nRef = *std::max_element(v.begin(), v.end());
    for (int n : v) {
      StudyConfig c = c0;
      c.packing.n = n;
      c.packing.radius = t_.radius * std::cbrt(static_cast<double>(n) / t_.n);
      const EngineState* packing = &basePacking;
      std::string packingName = "base";
      double packSecs = secondsTo.at(t_.settle_threshold);
      if (n != t_.n) {
        checkStop();
        std::fprintf(stderr, "tradeoff: packing N = %d, R = %.3g d...\n", n, c.packing.radius);
        try {
          json pinfo;
          sized[n] = packingFor(c, "size_" + std::to_string(n), &pinfo, &packSecs);
          packings_.push_back(pinfo);
          packing = &sized[n];
          packingName = "size_" + std::to_string(n);
        } catch (const StudyError& e) {
          add({{"sweep", "size"}, {"value", n}, {"tag", "size_" + std::to_string(n)}, {"reference", n == nRef},
               {"status", std::string("packing failed: ") + e.what()}});
          continue;
        }
      }
      Setting s = setting("size", n, c, packing, packingName);
      s.packingSeconds = packSecs;
      s.packingShared = n == t_.n;
      record(s, n == nRef, false);
    }
  }
  if (!t_.speeds.empty()) {
    const std::vector<double> v = withValue(t_.speeds, t_.wall_speed);
    for (double sp : v) {
      StudyConfig c = c0;
      c.sweep.speeds = {sp};
      record(setting("wall_speed", sp, c, &basePacking), sp == refOf(v, true), false);
    }
  }
  // With one run a setting, the noise of a run is measured apart: the base setting again from
  // nudged packings (with several, each setting's replicas measure it).
  if (t_.replicas == 1) {
    for (int k = 1; k <= t_.noise_replicas; ++k) {
      Setting s = setting("replica", k, c0, &basePacking);
      s.firstNudge = k;
      s.replicas = 1;
      s.tag = "replica_nudged_1e-9_" + std::to_string(k);
      record(s, false, false);
    }
  }
  EngineState reseeded;
  if (t_.seed_replica) {
    checkStop();
    StudyConfig c = c0;
    c.packing.seed = c0.packing.seed + 1;
    std::fprintf(stderr, "tradeoff: the seed replica's packing...\n");
    try {
      json pinfo;
      double secs = 0;
      reseeded = packingFor(c, "seed+1", &pinfo, &secs);
      packings_.push_back(pinfo);
      Setting s = setting("replica", -1, c, &reseeded, "seed+1");
      s.tag = "seed+1";
      s.packingSeconds = secs;
      s.packingShared = false;
      s.replicas = 1;
      record(s, false, false);
    } catch (const StudyError& e) {
      add({{"sweep", "replica"}, {"value", -1}, {"tag", "seed+1"}, {"status", std::string("packing failed: ") + e.what()}});
    }
  }
  const json out = assemble(true);
  writeFileAtomic(opt_.outDir + "/result.json", out.dump(1) + "\n");
  return out;
}

}  // namespace

nlohmann::json runTradeoff(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options,
                           const nlohmann::json* previous) {
  if (cfg.study != "tradeoff") throw StudyError("runTradeoff: the config is of study " + cfg.study);
  std::filesystem::create_directories(options.outDir);
  FolderLock lock(options.outDir);
  Runner r(cfg, cfgJson, options, previous);
  return r.run();
}

nlohmann::json resumeTradeoff(const std::string& outDir, const StudyOptions& options, ResolvedConfig* config) {
  const std::string path = outDir + "/result.json";
  json previous;
  try {
    previous = json::parse(readFile(path));
  } catch (const std::exception& e) {
    throw StateFileError(path + ": cannot be read as a tradeoff result: " + e.what());
  }
  if (!previous.is_object() || previous.value("study", "") != "tradeoff" || !previous.contains("config"))
    throw StateFileError(path + ": not a tradeoff result");
  if (previous.value("complete", false)) throw StateFileError(path + ": the tradeoff is complete; nothing to resume");
  ResolvedConfig rc;
  rc.config = fromJson(previous["config"]);
  validate(rc.config);
  rc.json = toJson(rc.config);
  if (rc.json != previous["config"])
    throw StateFileError(path + ": its config reads differently in this build; it cannot be resumed");
  if (config) *config = rc;
  return runTradeoff(rc.config, rc.json, options, &previous);
}

// Whether a run meets a tolerance, given its error e and one-sigma uncertainty u: "within" when
// even e + 2u is inside it, "beyond" when even e - 2u is outside, else the replicas cannot tell.
enum class Verdict { Within, Beyond, Undecided, NoValue };

std::vector<std::string> tradeoffRecommendations(const nlohmann::json& result, const std::vector<double>& tolerances) {
  std::vector<std::string> lines;
  if (!result.contains("runs")) return lines;
  const json& runs = result["runs"];
  auto pct = [](double f) { return num(100 * f) + " %"; };
  for (double tol : tolerances) {
    for (const QuantityDef& q : kQuantities) {
      std::ostringstream line;
      line << "for " << q.label << (q.raw ? " below " : " within ") << num(100 * tol) << " %: ";
      std::vector<std::string> parts;
      for (const SweepDef& sd : kSweeps) {
        // The runs of this sweep from the most accurate value outwards.
        std::vector<const json*> rs;
        for (const json& r : runs)
          if (r["sweep"] == sd.name) rs.push_back(&r);
        if (rs.size() < 2) continue;
        std::sort(rs.begin(), rs.end(), [&](const json* a, const json* b) {
          const double x = (*a)["value"].get<double>(), y = (*b)["value"].get<double>();
          return sd.accurateIsSmall ? x < y : x > y;
        });
        const std::string unit = (*rs.front()).value("unit", "");
        auto valueText = [&](const json* r) {
          std::string t = num((*r)["value"].get<double>());
          if (unit != "1" && !unit.empty()) t += " " + unit;
          return t;
        };
        auto field = [&](const json* r, const char* what) {
          if ((*r)["status"] != "ok" || !r->contains(what)) return kNaN;
          const json& e = (*r)[what];
          return e.contains(q.key) && !e[q.key].is_null() ? e[q.key].get<double>() : kNaN;
        };
        auto verdict = [&](const json* r) {
          const double e = field(r, "errors"), u = std::isfinite(field(r, "error_uncertainty")) ? field(r, "error_uncertainty") : 0.0;
          if (!std::isfinite(e)) return Verdict::NoValue;
          if (e + 2 * u <= tol) return Verdict::Within;
          if (e - 2 * u > tol) return Verdict::Beyond;
          return Verdict::Undecided;
        };
        auto describe = [&](const json* r) {
          const double e = field(r, "errors"), u = field(r, "error_uncertainty");
          std::string t = std::string(sd.phrase) + " = " + valueText(r) + " is ";
          if (!std::isfinite(e)) return t + ((*r)["status"] == "ok" ? std::string("without a value") : std::string((*r)["status"]));
          t += "off by " + pct(e);
          if (std::isfinite(u) && u > 0) t += " +- " + pct(2 * u);
          return t;
        };
        const json* ref = nullptr;
        for (const json* r : rs)
          if ((*r).value("reference", false)) ref = r;
        std::string p = sd.phrase;
        if (!ref || verdict(ref) == Verdict::NoValue) {
          parts.push_back(p + ": no value at the reference");
          continue;
        }
        // Walk outwards while every run so far is surely within the tolerance.
        const json* last = nullptr;
        const json* next = nullptr;
        for (const json* r : rs) {
          if (verdict(r) != Verdict::Within) { next = r; break; }
          last = r;
        }
        if (!last) p += ": not even the reference is resolved";
        else if (!next) p += ": any of the grid (" + valueText(rs.front()) + " .. " + valueText(rs.back()) + ")";
        else if (last == rs.front()) p += ": only the reference " + valueText(last);
        else p += std::string(sd.accurateIsSmall ? " at most " : " at least ") + valueText(last);
        if (next) {
          const Verdict v = verdict(next);
          p += " (" + describe(next) + (v == Verdict::Undecided ? ": undecided at this precision" : "");
          // Where the setting surely breaks the tolerance, if the grid goes that far.
          if (v != Verdict::Beyond) {
            auto it = std::find(rs.begin(), rs.end(), next);
            for (++it; it != rs.end(); ++it)
              if (verdict(*it) == Verdict::Beyond) {
                p += "; surely not " + valueText(*it) + ": off by " + pct(field(*it, "errors")) + " +- " +
                     pct(2 * field(*it, "error_uncertainty"));
                break;
              }
          }
          p += ")";
        }
        parts.push_back(p);
      }
      for (size_t k = 0; k < parts.size(); ++k) line << (k ? ", " : "") << parts[k];
      // How many replicas would decide the tolerance: two means of M runs differ by
      // sigma_1 sqrt(2/M) (sigma_1 the relative scatter of one run, the rms difference of two
      // runs over sqrt 2), and "within" needs twice that below the tolerance.
      const double rms = result.contains("noise_floor") && result["noise_floor"].contains("nudged_rms")
                             ? result["noise_floor"]["nudged_rms"].value(q.key, kNaN)
                             : kNaN;
      if (!q.model && std::isfinite(rms) && rms > 0) {
        const double sigma1 = rms / std::sqrt(2.0);
        const double needed = std::ceil(8 * sigma1 * sigma1 / (tol * tol));
        const int have = result.contains("base") ? result["base"].value("replicas", 1) : 1;
        line << "; one run scatters by " << pct(sigma1) << ", so deciding " << num(100 * tol) << " % takes about "
             << static_cast<long long>(needed) << (needed == 1 ? " run" : " runs") << " a setting (this grid: " << have << ")";
      }
      lines.push_back(line.str());
    }
  }
  return lines;
}

}  // namespace silodem::studies
