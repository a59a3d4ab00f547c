#pragma once
// A small `tradeoff` result (studies/include/silodem/studies/results/tradeoff_result.h), made
// by the tests and written as result.json through its one JSON form: the sweeps of the
// README's accuracy-against-cost table with errors shaped like the measured ones, three nudged
// replicas, one failed run, runs that repeat the base run, and the Pareto fronts.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "silodem/studies/results/tradeoff_quantities.h"
#include "silodem/studies/results/tradeoff_result.h"

namespace tradeoff_fixture {

using namespace silodem::studies;

inline const std::vector<std::string>& keys() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> out;
    for (const TradeoffQuantityDef& q : tradeoffQuantities()) out.push_back(q.key);
    return out;
  }();
  return k;
}

inline std::vector<TradeoffQuantity> quantities() {
  std::vector<TradeoffQuantity> out;
  for (const TradeoffQuantityDef& q : tradeoffQuantities())
    out.push_back({q.key, q.unit, q.label, q.raw ? kErrorIsValue : kErrorIsRelative, q.perR});
  return out;
}

// errors: one per key, in keys() order; sigma likewise, where given.
inline TradeoffRun run(const std::string& sweep, double value, const std::string& unit, const std::string& tag,
                       double seconds, const std::vector<double>& errors, bool reference = false,
                       const std::vector<double>& sigma = {}) {
  TradeoffRun r;
  r.sweep = sweep;
  r.value = value;
  r.unit = unit;
  r.tag = tag;
  r.status = "ok";
  r.reference = reference;
  r.wallSeconds = seconds;
  r.particleStepsPerSecond = 800.0 * 200000.0 / seconds;
  for (std::size_t i = 0; i < keys().size() && i < errors.size(); ++i) r.errors[keys()[i]] = errors[i];
  for (std::size_t i = 0; i < keys().size() && i < sigma.size(); ++i) r.errorUncertainty[keys()[i]] = sigma[i];
  return r;
}

// A setting that repeats the base run within its sweep.
inline TradeoffRun repeat(const std::string& sweep, double value, const std::string& unit, const std::string& tag) {
  TradeoffRun r = run(sweep, value, unit, tag, 12.5, {0, 0, 0, 0, 0, 0, 0, 3.5e-4});
  r.sameRunAs = "base";
  return r;
}

// The non-dominated runs per key, by increasing cost, as studies/ computes them.
inline std::map<std::string, std::vector<TradeoffParetoPoint>> paretoFronts(const std::vector<TradeoffRun>& runs) {
  std::map<std::string, std::vector<TradeoffParetoPoint>> out;
  for (const std::string& key : keys()) {
    std::vector<TradeoffParetoPoint> pts;
    for (const TradeoffRun& r : runs)
      if (r.sweep != "replica" && r.ok() && !r.duplicate() && std::isfinite(r.error(key)) && r.error(key) != 0)
        pts.push_back({r.tag, r.wallSeconds, r.error(key)});
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.wallSeconds < b.wallSeconds; });
    double best = std::numeric_limits<double>::infinity();
    for (const TradeoffParetoPoint& p : pts)
      if (p.error < best) {
        best = p.error;
        out[key].push_back(p);
      }
  }
  return out;
}

inline const std::vector<std::string>& recommendations() {
  static const std::vector<std::string> r{
      "for restitution (worst impact phase) within 1 %: dt at most 0.0002 tau",
      "for energy drift < 1 %: dt at most 0.00045 tau",
      "for kappa after relaxation within 5 %: not resolved: replica noise 42 % exceeds it (use replicas or a larger pile)"};
  return r;
}

inline TradeoffResult result() {
  const double n = std::numeric_limits<double>::quiet_NaN();
  std::vector<TradeoffRun> runs;
  runs.push_back(run("base", 1e-4, "tau", "base", 12.5, {0, 0, 0, 0, 0, 0, 0, 3.5e-4}, true));
  runs.push_back(run("dt", 2e-5, "tau", "dt_2e-05", 109.0, {0, 0, 0, 0, 0, 0, 5e-4, 5e-6}, true));
  runs.push_back(run("dt", 5e-5, "tau", "dt_5e-05", 29.5, {0.0026, 0.01, 0.049, 0.054, 0.52, 0.07, 0.0018, 8.5e-5},
                     false, {0.08, 0.05, 0.3, 0.2, 0.1, 0.03, n, n}));
  runs.push_back(repeat("dt", 1e-4, "tau", "dt_0.0001"));
  runs.push_back(run("dt", 2e-4, "tau", "dt_0.0002", 4.9, {0.0053, 0.02, 0.019, 0.026, 0.24, 0.035, 0.0087, 1.5e-3}));
  runs.push_back(run("dt", 4.5e-4, "tau", "dt_0.00045", 3.8, {0.013, 0.03, 0.058, 0.067, 0.68, 0.19, 0.021, 9.8e-3}));
  runs.push_back(run("dt", 1e-3, "tau", "dt_0.001", 1.1, {0.021, 0.05, 0.087, 0.075, 0.36, 0.175, 0.066, 6.4e-2},
                     false, {0.08, 0.05, 0.3, 0.2, 0.1, 0.03, n, n}));
  runs.push_back(repeat("kn", 2e5, "mg/d", "kn_200000"));
  runs.push_back(run("kn", 2e4, "mg/d", "kn_20000", 8.9, {0.06, 0.05, 0.165, 0.196, 1.0, 6.2, 0.0035, 4.1e-4}));
  runs.push_back(run("kn", 2e3, "mg/d", "kn_2000", 4.9, {0.254, 0.3, 0.447, 0.81, 2.84, 35.8, 0.0035, 5e-4}));
  runs.push_back(run("skin", 0.1, "d", "skin_0.1", 11.2, {0, 0, 0, 0, 0, 0, 0.0035, 3.5e-4}, true));
  runs.push_back(run("skin", 0.6, "d", "skin_0.6", 13.8, {0, 0, 0, 0, 0, 0, 0.0035, 3.5e-4}));
  runs.push_back(run("wall_speed", 0.03, "d/tau", "wall_speed_0.03", 17.8, {0, 0, 0, 0, 0, 0, 0.0035, 3.5e-4}, true));
  runs.push_back(run("wall_speed", 0.3, "d/tau", "wall_speed_0.3", 12.3, {0.36, 0.05, 0.83, 0.46, 0.43, 0.1, 0.0035, 3.5e-4}));
  runs.push_back(run("wall_speed", 1.0, "d/tau", "wall_speed_1", 11.2, {0.41, 1.2, 0.86, 0.46, 0.86, 0.2, 0.0035, 3.5e-4}));
  runs.push_back(run("replica", 1, "", "nudged_1", 12.4, {0.021, 0.03, 0.093, 0.12, 0.03, 0.05, 0, 0}));
  runs.push_back(run("replica", 2, "", "nudged_2", 12.6, {0.013, 0.02, 0.195, 0.20, 0.12, 0.02, 0, 0}));
  runs.push_back(run("replica", 3, "", "nudged_3", 12.5, {0.22, 0.1, 0.72, 0.42, 0.12, 0.08, 0, 0}));
  TradeoffRun failed = run("size", 200, "1", "size_200", n, {});
  failed.status = "numerical failure: overlap 0.12 d above model.max_overlap at step 40211";
  runs.push_back(failed);

  TradeoffResult r;
  r.preset = "quick";
  r.config = nlohmann::json::object();
  r.complete = true;
  r.machine = {2, 1};
  r.base.n = 800;
  r.base.radius = 4.0;
  r.base.dt = 1e-4;
  r.base.replicas = 1;
  r.quantities = quantities();
  r.runs = runs;
  r.noiseFloor.nudgedMax = {{"saturation_stress", 0.22}, {"min_saturation_stress", 0.1}, {"janssen_l", 0.72},
                            {"kappa", 0.42},             {"height_change_percent", 0.12}, {"max_overlap", 0.08}};
  r.pareto = paretoFronts(runs);
  r.recommendations = recommendations();
  return r;
}

inline void write(const std::filesystem::path& dir, const nlohmann::json& r) {
  std::ofstream(dir / "result.json") << r.dump(1);
}

inline void write(const std::filesystem::path& dir, const TradeoffResult& r = result()) { write(dir, toJson(r)); }

}  // namespace tradeoff_fixture
