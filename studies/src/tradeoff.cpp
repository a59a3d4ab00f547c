#include "silodem/studies/tradeoff.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
  std::string tag;
};

class Runner {
 public:
  Runner(const StudyConfig& base, const TradeoffOptions& o, const RunControl& control)
      : base_(base), o_(o), control_(control) {
    namespace fs = std::filesystem;
    if (o.outDir.empty()) throw StudyError("tradeoff: no output folder given");
    fs::create_directories(o.outDir + "/runs/snapshots");
  }

  json run();

 private:
  StudyConfig baseConfig() const;
  RunControl sub(const std::string& what) const;
  void checkStop();
  json runSetting(const Setting& s);
  Restitution restitutionFor(const StudyConfig& c);
  double driftFor(const StudyConfig& c, const EngineState& packing);
  void add(json entry);
  json assemble(bool complete) const;
  void write(bool complete) const;

  const StudyConfig& base_;
  const TradeoffOptions& o_;
  const RunControl& control_;
  json runs_ = json::array();
  json packings_ = json::array();
  std::map<std::string, json> cache_;  // results of identical settings, by config
  std::map<std::string, Restitution> restitution_;
  std::map<std::string, double> drift_;
};

StudyConfig Runner::baseConfig() const {
  StudyConfig c = base_;
  c.study = "tradeoff";
  c.packing.n = o_.n;
  c.packing.radius = o_.radius;
  c.packing.settle_threshold = o_.settleThreshold;
  c.sweep.speeds = {o_.wallSpeed};
  c.sweep.move_distance = o_.moveDistance;
  c.sweep.move_time = 0;
  c.sweep.snapshot_distances = {0.3 * o_.moveDistance};
  c.sweep.relax_threshold = o_.settleThreshold;
  c.sweep.relax_max_time = o_.relaxMaxTime;
  return c;
}

RunControl Runner::sub(const std::string& what) const {
  RunControl r = control_;
  if (control_.progress) {
    auto outer = control_.progress;
    r.progress = [outer, what](const Progress& p) {
      Progress q = p;
      q.phase = "tradeoff " + what + ": " + p.phase;
      outer(q);
    };
  }
  return r;
}

void Runner::checkStop() {
  if (control_.stopRequested && control_.stopRequested()) {
    write(false);
    throw StopRequested("tradeoff stopped on request; the runs done so far are in " + o_.outDir +
                        "/tradeoff.json");
  }
}

std::string modelKey(const StudyConfig& c) {
  const ContactParams& k = c.model.contact;
  std::ostringstream s;
  s.precision(17);
  s << int(k.law) << ' ' << k.kn << ' ' << k.kt << ' ' << k.gamma_n << ' ' << k.gamma_t << ' ' << c.model.dt;
  return s.str();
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
  // Identical settings (the base value of each sweep) run once.
  std::ostringstream key;
  key.precision(17);
  key << modelKey(c) << ' ' << c.model.skin << ' ' << c.packing.n << ' ' << c.packing.radius << ' '
      << c.packing.settle_threshold << ' ' << c.sweep.speeds[0] << ' ' << c.sweep.move_distance << ' '
      << c.packing.seed << ' ' << s.packingName;
  auto hit = cache_.find(key.str());
  if (hit != cache_.end()) {
    json r = hit->second;
    for (const char* k : {"sweep", "value", "unit", "tag", "packing_seconds", "packing_shared"}) r[k] = e[k];
    r["same_run_as"] = hit->second["tag"];
    return r;
  }
  checkStop();
  std::fprintf(stderr, "tradeoff: %s = %s ...\n", s.sweep.c_str(), num(s.value).c_str());
  try {
    const auto t0 = Clock::now();
    int64_t steps = 0;
    EngineState start = *s.packing;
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
      e["resettle"] = {{"settled", ok}, {"time", quantity(sim.time() - t, "tau")}};
      steps += std::llround((sim.time() - t) / c.model.dt) * static_cast<int64_t>(sim.particles().size());
      start = restartedAtZero(sim.saveState());
    }
    const WallRunResult w =
        runWall(c, start, c.sweep.speeds[0], o_.outDir + "/runs", s.tag, sub(s.sweep + "=" + num(s.value)));
    const double secs = since(t0);
    steps += w.particleSteps;
    e["status"] = "ok";
    e["wall_seconds"] = quantity(secs, "s");
    e["particle_steps"] = steps;
    e["particle_steps_per_second"] = quantity(steps / std::max(secs, 1e-9), "1/s");
    e["relaxed_to_threshold"] = w.run.at("relaxed_to_threshold");
    e["relax_time"] = w.run.at("relax_time");
    const json& sum = w.summary;
    auto val = [&](const char* k) {
      const json& q = sum.at(k).at("value");
      return q.is_null() ? kNaN : q.get<double>();
    };
    double maxOverlap = 0;
    for (const json& snap : w.run.at("snapshots")) {
      const json& q = snap.at("max_overlap").at("value");
      if (!q.is_null()) maxOverlap = std::max(maxOverlap, q.get<double>());
    }
    json& r = e["results"];
    r["saturation_stress"] = quantity(val("final_saturation_stress"), "mg/d^2");
    r["min_saturation_stress"] = quantity(val("min_saturation_stress"), "mg/d^2");
    r["janssen_l"] = quantity(val("final_l"), "d");
    r["kappa"] = quantity(val("final_kappa"), "1");
    r["height_change_percent"] = quantity(val("height_change_percent"), "%");
    r["max_overlap"] = quantity(maxOverlap, "d");
    const Restitution e = restitutionFor(c);
    r["restitution"] = quantity(e.mean, "1");
    // A single impact's restitution depends on where within a step it begins: the spread over
    // 16 phases is what one collision may get.
    r["restitution_phase_range"] = quantities(std::vector<double>{e.min, e.max}, "1");
    r["energy_drift"] = quantity(driftFor(c, *s.packing), "1");
    r["initial_saturation_stress"] = quantity(val("initial_saturation_stress"), "mg/d^2");
    r["final_apparent_mass"] = quantity(val("final_apparent_mass"), "1");
  } catch (const NumericalFailure& f) {
    e["status"] = std::string("numerical failure: ") + f.what();
  } catch (const StudyError& f) {
    e["status"] = std::string("failed: ") + f.what();
  }
  cache_[key.str()] = e;
  return e;
}

void Runner::add(json entry) {
  runs_.push_back(std::move(entry));
  write(false);
}

double valueOf(const json& run, const char* key) {
  if (!run.contains("results") || !run["results"].contains(key)) return kNaN;
  const json& v = run["results"][key]["value"];
  return v.is_null() ? kNaN : v.get<double>();
}

double normalised(const json& run, const QuantityDef& q, bool bySize) {
  double v = valueOf(run, q.key);
  if (bySize && q.perR) v /= run["scene"]["radius"]["value"].get<double>();
  return v;
}

// Errors of every run relative to the reference of its sweep (and of the replicas relative to
// the base run).
void fillErrors(json& runs) {
  for (json& r : runs) {
    const std::string sweep = r["sweep"];
    const json* ref = nullptr;
    for (const json& c : runs)
      if (sweep == "replica" ? c.value("is_base", false) : (c["sweep"] == sweep && c.value("reference", false)))
        ref = &c;
    json err = json::object();
    if (ref && r["status"] == "ok" && (*ref)["status"] == "ok") {
      const bool bySize = sweep == "size";
      for (const QuantityDef& q : kQuantities) {
        const double v = normalised(r, q, bySize), v0 = normalised(*ref, q, bySize);
        double e = q.raw ? std::fabs(v) : std::fabs(v - v0) / std::fabs(v0);
        if (std::string(q.key) == "restitution" && r["results"].contains("restitution_phase_range")) {
          // What one impact may get: the worst phase, against the reference's mean.
          const json& range = r["results"]["restitution_phase_range"]["values"];
          if (!range[0].is_null() && !range[1].is_null())
            e = std::max(std::fabs(range[0].get<double>() - v0), std::fabs(range[1].get<double>() - v0)) / std::fabs(v0);
        }
        err[q.key] = std::isfinite(e) ? json(e) : json(nullptr);
      }
    }
    r["errors"] = err;
    r["errors_relative_to"] = ref ? (*ref)["tag"] : json(nullptr);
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
      if (!e.contains(q.key) || e[q.key].is_null()) continue;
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
  out["study"] = "tradeoff";
  out["complete"] = complete;
  out["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}, {"threads", base_.threads}};
  const StudyConfig c = baseConfig();
  out["base"] = {{"n", c.packing.n},
                 {"radius", quantity(c.packing.radius, "d")},
                 {"dt", quantity(c.model.dt, "tau")},
                 {"kn", quantity(c.model.contact.kn, "mg/d")},
                 {"gamma_n", quantity(c.model.contact.gamma_n, "sqrt(g/d)")},
                 {"skin", quantity(c.model.skin, "d")},
                 {"wall_speed", quantity(o_.wallSpeed, "d/tau")},
                 {"move_distance", quantity(o_.moveDistance, "d")},
                 {"settle_threshold", quantity(o_.settleThreshold, "mgd")},
                 {"relax_max_time", quantity(o_.relaxMaxTime, "tau")},
                 {"seed", c.packing.seed}};
  json qs = json::array();
  for (const QuantityDef& q : kQuantities)
    qs.push_back({{"key", q.key}, {"unit", q.unit}, {"label", q.label},
                  {"error", q.raw ? "the value itself" : "|x - x_ref| / |x_ref|"},
                  {"divided_by_R_in_size_sweep", q.perR}});
  out["quantities"] = qs;
  out["cost"] = "wall_seconds: the wall movement and relaxation (and the re-settling of a softer model); "
                "packing_seconds: the pour that made its packing (shared packings are made once); "
                "particle-steps count every particle, mobile and base";
  out["packings"] = packings_;
  json runs = runs_;
  fillErrors(runs);
  out["runs"] = runs;
  // Per replica, and the largest over the nudged ones, which the recommendations use.
  json floor = json::object(), nudgedMax = json::object();
  for (const json& r : runs) {
    if (r["sweep"] != "replica") continue;
    floor[r["tag"].get<std::string>()] = r["errors"];
    if (r["tag"].get<std::string>().find("nudged") == std::string::npos) continue;
    for (const QuantityDef& q : kQuantities)
      if (!q.model && r["errors"].contains(q.key) && !r["errors"][q.key].is_null())
        nudgedMax[q.key] = std::max(nudgedMax.value(q.key, 0.0), r["errors"][q.key].get<double>());
  }
  floor["nudged_max"] = nudgedMax;
  out["noise_floor"] = floor;
  out["pareto"] = paretoFronts(runs);
  out["recommendations"] = tradeoffRecommendations(out, o_.tolerances);
  return out;
}

void Runner::write(bool complete) const {
  writeFileAtomic(o_.outDir + "/tradeoff.json", assemble(complete).dump(2) + "\n");
}

std::vector<double> withValue(std::vector<double> v, double x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  return v;
}

json Runner::run() {
  const StudyConfig c0 = baseConfig();
  auto packingEntry = [&](const std::string& name, const PourResult& p, double extraSeconds) {
    packings_.push_back({{"name", name},
                         {"particles", p.state.particles.size()},
                         {"pour_time", quantity(p.pourTime, "tau")},
                         {"settle_time", quantity(p.settleTime, "tau")},
                         {"wall_seconds", quantity(p.wallSeconds + extraSeconds, "s")},
                         {"particle_steps_per_second", quantity(p.particleSteps / std::max(p.wallSeconds, 1e-9), "1/s")}});
  };

  // The base packing, poured to the loosest threshold of the settle sweep and settled on to each
  // tighter one; the state at the base threshold is the base packing.
  std::vector<double> thresholds = withValue(o_.settleThresholds, o_.settleThreshold);
  std::sort(thresholds.begin(), thresholds.end(), std::greater<double>());
  StudyConfig pc = c0;
  pc.packing.settle_threshold = thresholds.front();
  std::fprintf(stderr, "tradeoff: pouring the base packing (N = %d, R = %g d)...\n", pc.packing.n, pc.packing.radius);
  const PourResult pour = pourPacking(pc, sub("pour"));
  std::map<double, EngineState> byThreshold;
  std::map<double, double> secondsTo;
  byThreshold[thresholds.front()] = pour.state;
  secondsTo[thresholds.front()] = pour.wallSeconds;
  {
    Simulation sim(sceneFor(pc));
    sim.setMaxOverlapAllowed(pc.model.max_overlap);
    sim.loadState(pour.state);
    double secs = pour.wallSeconds;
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
  const EngineState& basePacking = byThreshold.at(o_.settleThreshold);
  packingEntry("base", pour, secondsTo.at(o_.settleThreshold) - pour.wallSeconds);

  auto setting = [&](const std::string& sweep, double value, const StudyConfig& cfg, const EngineState* packing,
                     const std::string& packingName = "base") {
    Setting s;
    s.sweep = sweep;
    s.value = value;
    s.cfg = cfg;
    s.packing = packing;
    s.packingName = packingName;
    s.packingSeconds = secondsTo.at(o_.settleThreshold);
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

  if (!o_.dts.empty()) {
    const std::vector<double> v = withValue(o_.dts, c0.model.dt);
    for (double dt : v) {
      StudyConfig c = c0;
      c.model.dt = dt;
      record(setting("dt", dt, c, &basePacking), dt == refOf(v, true), false);
    }
  }
  if (!o_.kns.empty()) {
    const std::vector<double> v = withValue(o_.kns, c0.model.contact.kn);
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
  if (!o_.skins.empty()) {
    const std::vector<double> v = withValue(o_.skins, c0.model.skin);
    for (double skin : v) {
      StudyConfig c = c0;
      c.model.skin = skin;
      // Skin changes the cost only; the base skin is the reference.
      record(setting("skin", skin, c, &basePacking), skin == c0.model.skin, false);
    }
  }
  if (!o_.settleThresholds.empty()) {
    for (double t : thresholds) {
      StudyConfig c = c0;
      c.packing.settle_threshold = t;
      c.sweep.relax_threshold = t;
      Setting s = setting("settle_threshold", t, c, &byThreshold.at(t),
                          t == o_.settleThreshold ? "base" : "settled_to_" + num(t));
      s.packingSeconds = secondsTo.at(t);
      s.packingShared = t == o_.settleThreshold;
      record(s, t == thresholds.back(), false);
    }
  }
  // Packings of other sizes, poured as they are needed and kept until the sweep is done.
  std::map<int, EngineState> sized;
  if (!o_.sizes.empty()) {
    std::vector<int> v = o_.sizes;
    if (std::find(v.begin(), v.end(), o_.n) == v.end()) v.push_back(o_.n);
    const int nRef = *std::max_element(v.begin(), v.end());
    for (int n : v) {
      StudyConfig c = c0;
      c.packing.n = n;
      c.packing.radius = o_.radius * std::cbrt(static_cast<double>(n) / o_.n);
      const EngineState* packing = &basePacking;
      std::string packingName = "base";
      double packSecs = secondsTo.at(o_.settleThreshold);
      if (n != o_.n) {
        checkStop();
        std::fprintf(stderr, "tradeoff: pouring N = %d, R = %.3g d...\n", n, c.packing.radius);
        try {
          const PourResult p = pourPacking(c, sub("pour N=" + std::to_string(n)));
          packingEntry("size_" + std::to_string(n), p, 0);
          sized[n] = p.state;
          packing = &sized[n];
          packingName = "size_" + std::to_string(n);
          packSecs = p.wallSeconds;
        } catch (const StudyError& e) {
          add({{"sweep", "size"}, {"value", n}, {"tag", "size_" + std::to_string(n)}, {"reference", n == nRef},
               {"status", std::string("packing failed: ") + e.what()}});
          continue;
        }
      }
      Setting s = setting("size", n, c, packing, packingName);
      s.packingSeconds = packSecs;
      s.packingShared = n == o_.n;
      record(s, n == nRef, false);
    }
  }
  if (!o_.speeds.empty()) {
    const std::vector<double> v = withValue(o_.speeds, o_.wallSpeed);
    for (double sp : v) {
      StudyConfig c = c0;
      c.sweep.speeds = {sp};
      record(setting("wall_speed", sp, c, &basePacking), sp == refOf(v, true), false);
    }
  }
  for (int k = 0; k < o_.perturbedReplicas; ++k) {
    // The same packing with every mobile grain moved by ~1e-9 d: what chaos alone does.
    EngineState nudged = basePacking;
    std::mt19937_64 rng(7 + k);
    std::uniform_real_distribution<double> u(-1e-9, 1e-9);
    for (size_t i = 0; i < nudged.particles.size(); ++i)
      if (!nudged.particles.immobile[i]) nudged.particles.pos[i] += Vec3{u(rng), u(rng), u(rng)};
    Setting s = setting("replica", k, c0, &nudged, "nudged_" + std::to_string(k));
    s.tag = "replica_nudged_1e-9_" + std::to_string(k + 1);
    record(s, false, false);
  }
  EngineState reseeded;
  if (o_.seedReplica) {
    checkStop();
    StudyConfig c = c0;
    c.packing.seed = c0.packing.seed + 1;
    std::fprintf(stderr, "tradeoff: pouring the seed replica...\n");
    try {
      const PourResult p = pourPacking(c, sub("pour seed+1"));
      packingEntry("seed_replica", p, 0);
      reseeded = p.state;
      Setting s = setting("replica", -1, c, &reseeded, "seed+1");
      s.tag = "replica_seed+1";
      s.packingSeconds = p.wallSeconds;
      s.packingShared = false;
      record(s, false, false);
    } catch (const StudyError& e) {
      add({{"sweep", "replica"}, {"value", -1}, {"tag", "replica_seed+1"}, {"status", std::string("packing failed: ") + e.what()}});
    }
  }
  const json out = assemble(true);
  writeFileAtomic(o_.outDir + "/tradeoff.json", out.dump(2) + "\n");
  return out;
}

}  // namespace

nlohmann::json runTradeoff(const StudyConfig& base, const TradeoffOptions& options, const RunControl& control) {
  Runner r(base, options, control);
  return r.run();
}

std::vector<std::string> tradeoffRecommendations(const nlohmann::json& result, const std::vector<double>& tolerances) {
  std::vector<std::string> lines;
  if (!result.contains("runs")) return lines;
  const json& runs = result["runs"];
  // The noise of a single run: the same packing nudged by 1e-9 d (what chaos does to any change
  // of setting), and another seed (what separates two packings; it adds to the size sweep, whose
  // runs come from different pours).
  auto floorOf = [&](const char* key, const char* which) {
    double f = 0;
    if (!result.contains("noise_floor")) return f;
    for (auto it = result["noise_floor"].begin(); it != result["noise_floor"].end(); ++it)
      if (it.key().find(which) != std::string::npos && it.value().contains(key) && !it.value()[key].is_null())
        f = std::max(f, it.value()[key].get<double>());
    return f;
  };
  auto pct = [](double f) { return num(100 * f) + " %"; };
  for (double tol : tolerances) {
    for (const QuantityDef& q : kQuantities) {
      const double nudged = q.model ? 0.0 : floorOf(q.key, "nudged");
      const double seeded = q.model ? 0.0 : floorOf(q.key, "seed");
      const bool resolved = nudged <= tol;
      std::ostringstream line;
      line << "for " << q.label << (q.raw ? " below " : " within ") << num(100 * tol) << " %: ";
      if (!resolved)
        line << "NOT RESOLVED by single runs (a 1e-9 d nudge of the packing moves it by up to " << pct(nudged)
             << ", another seed by " << pct(seeded) << "); at that noise level: ";
      std::vector<std::string> parts, beyond;
      for (const SweepDef& sd : kSweeps) {
        const double limit = std::max(tol, std::string(sd.name) == "size" ? std::max(nudged, seeded) : nudged);
        // The runs of this sweep from the most accurate value outwards.
        std::vector<const json*> rs;
        for (const json& r : runs)
          if (r["sweep"] == sd.name) rs.push_back(&r);
        if (rs.size() < 2) continue;
        std::sort(rs.begin(), rs.end(), [&](const json* a, const json* b) {
          const double x = (*a)["value"].get<double>(), y = (*b)["value"].get<double>();
          return sd.accurateIsSmall ? x < y : x > y;
        });
        const std::string unit = (*rs.front())["unit"];
        auto valueText = [&](const json* r) {
          std::string t = num((*r)["value"].get<double>());
          if (unit != "1") t += " " + unit;
          return t;
        };
        auto errorOf = [&](const json* r) {
          const json& e = (*r)["errors"];
          return (*r)["status"] == "ok" && e.contains(q.key) && !e[q.key].is_null() ? e[q.key].get<double>() : kNaN;
        };
        // Walk outwards while every run so far meets the limit.
        const json* last = nullptr;
        bool allOk = true;
        for (const json* r : rs) {
          if (!(errorOf(r) <= limit)) { allOk = false; break; }
          last = r;
        }
        for (const json* r : rs)
          if (!(errorOf(r) <= limit))
            beyond.push_back(std::string(sd.phrase) + " = " + valueText(r) + ": " +
                             (std::isfinite(errorOf(r)) ? pct(errorOf(r)) : std::string((*r)["status"])));
        const json* ref = nullptr;
        for (const json* r : rs)
          if ((*r).value("reference", false)) ref = r;
        const bool refHasValue = ref && (*ref)["status"] == "ok" && (*ref)["results"].contains(q.key) &&
                                 !(*ref)["results"][q.key]["value"].is_null();
        std::string p = sd.phrase;
        if (!refHasValue) p += ": no value at the reference";
        else if (!last) p += ": none of the grid";
        else if (allOk) p += ": any of the grid (" + valueText(rs.front()) + " .. " + valueText(rs.back()) + ")";
        else if (last == rs.front()) p += ": only the reference " + valueText(last);
        else p += std::string(sd.accurateIsSmall ? " at most " : " at least ") + valueText(last);
        parts.push_back(p);
      }
      for (size_t k = 0; k < parts.size(); ++k) line << (k ? ", " : "") << parts[k];
      if (!resolved) {
        line << "; beyond the noise: ";
        if (beyond.empty()) line << "no setting of the grid";
        for (size_t k = 0; k < beyond.size(); ++k) line << (k ? ", " : "") << beyond[k];
      }
      lines.push_back(line.str());
    }
  }
  return lines;
}

}  // namespace silodem::studies
