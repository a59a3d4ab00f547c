#pragma once
// A small `tradeoff` result.json (studies/src/tradeoff.cpp), written by the tests: the sweeps of
// the README's accuracy-against-cost table with errors shaped like the measured ones, three
// nudged replicas, one failed run, runs that repeat the base run, and the Pareto fronts.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace tradeoff_fixture {

using nlohmann::json;

inline const std::vector<std::string>& keys() {
  static const std::vector<std::string> k{"saturation_stress", "min_saturation_stress", "janssen_l",
                                          "kappa", "height_change_percent", "max_overlap",
                                          "restitution", "energy_drift"};
  return k;
}

inline json quantities() {
  const char* units[] = {"mg/d^2", "mg/d^2", "d", "1", "%", "d", "1", "1"};
  const char* labels[] = {"saturation stress after relaxation", "minimum saturation stress while moving",
                          "Janssen l after relaxation", "kappa after relaxation", "height change",
                          "maximum overlap", "restitution (worst impact phase)", "energy drift"};
  json q = json::array();
  for (std::size_t i = 0; i < keys().size(); ++i)
    q.push_back({{"key", keys()[i]}, {"unit", units[i]}, {"label", labels[i]},
                 {"error", i == 7 ? "the value itself" : "|x - x_ref| / |x_ref|"}});
  return q;
}

// errors: one per key, in keys() order; NaN becomes null.
inline json run(const std::string& sweep, double value, const std::string& unit, const std::string& tag,
                double seconds, const std::vector<double>& errors, bool reference = false,
                const std::vector<double>& sigma = {}) {
  json e = json::object(), u = json::object();
  for (std::size_t i = 0; i < keys().size(); ++i) {
    e[keys()[i]] = i < errors.size() && errors[i] == errors[i] ? json(errors[i]) : json(nullptr);
    if (i < sigma.size()) u[keys()[i]] = sigma[i] == sigma[i] ? json(sigma[i]) : json(nullptr);
  }
  json r = {{"sweep", sweep}, {"value", value}, {"unit", unit}, {"tag", tag}, {"status", "ok"},
            {"reference", reference}, {"wall_seconds", {{"value", seconds}, {"unit", "s"}}},
            {"particle_steps_per_second", {{"value", 800.0 * 200000.0 / seconds}, {"unit", "1/s"}}},
            {"results", json::object()}, {"errors", e}};
  if (!sigma.empty()) r["error_uncertainty"] = u;
  return r;
}

// The non-dominated runs per key, by increasing cost, as studies/ computes them.
inline json paretoFronts(const json& runs) {
  json out = json::object();
  for (const std::string& key : keys()) {
    std::vector<std::pair<double, json>> pts;
    for (const json& r : runs) {
      if (r["sweep"] == "replica" || r.value("status", "") != "ok" || r.contains("same_run_as")) continue;
      if (!r["errors"][key].is_number()) continue;
      pts.push_back({r["wall_seconds"]["value"].get<double>(),
                     {{"tag", r["tag"]}, {"wall_seconds", r["wall_seconds"]["value"]}, {"error", r["errors"][key]}}});
    }
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    json front = json::array();
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [cost, p] : pts)
      if (p["error"].get<double>() < best) {
        best = p["error"].get<double>();
        front.push_back(p);
      }
    out[key] = front;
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

inline json result() {
  const double n = std::numeric_limits<double>::quiet_NaN();
  json runs = json::array();
  runs.push_back(run("base", 1e-4, "tau", "base", 12.5, {0, 0, 0, 0, 0, 0, 0, 3.5e-4}, true));
  runs.push_back(run("dt", 2e-5, "tau", "dt_2e-05", 109.0, {0, 0, 0, 0, 0, 0, 5e-4, 5e-6}, true));
  runs.push_back(run("dt", 5e-5, "tau", "dt_5e-05", 29.5, {0.0026, 0.01, 0.049, 0.054, 0.52, 0.07, 0.0018, 8.5e-5},
                     false, {0.08, 0.05, 0.3, 0.2, 0.1, 0.03, n, n}));
  runs.push_back({{"sweep", "dt"}, {"value", 1e-4}, {"unit", "tau"}, {"tag", "dt_0.0001"}, {"same_run_as", "base"}});
  runs.push_back(run("dt", 2e-4, "tau", "dt_0.0002", 4.9, {0.0053, 0.02, 0.019, 0.026, 0.24, 0.035, 0.0087, 1.5e-3}));
  runs.push_back(run("dt", 4.5e-4, "tau", "dt_0.00045", 3.8, {0.013, 0.03, 0.058, 0.067, 0.68, 0.19, 0.021, 9.8e-3}));
  runs.push_back(run("dt", 1e-3, "tau", "dt_0.001", 1.1, {0.021, 0.05, 0.087, 0.075, 0.36, 0.175, 0.066, 6.4e-2},
                     false, {0.08, 0.05, 0.3, 0.2, 0.1, 0.03, n, n}));
  runs.push_back({{"sweep", "kn"}, {"value", 2e5}, {"unit", "mg/d"}, {"tag", "kn_200000"}, {"same_run_as", "base"}});
  runs.push_back(run("kn", 2e4, "mg/d", "kn_20000", 8.9, {0.06, 0.05, 0.165, 0.196, 1.0, 6.2, 0.0035, 4.1e-4}));
  runs.push_back(run("kn", 2e3, "mg/d", "kn_2000", 4.9, {0.254, 0.3, 0.447, 0.81, 2.84, 35.8, 0.0035, 5e-4}));
  runs.push_back(run("skin", 0.1, "d", "skin_0.1", 11.2, {0, 0, 0, 0, 0, 0, 0.0035, 3.5e-4}, true));
  runs.push_back(run("skin", 0.6, "d", "skin_0.6", 13.8, {0, 0, 0, 0, 0, 0, 0.0035, 3.5e-4}));
  runs.push_back(run("wall_speed", 0.03, "d/tau", "wall_speed_0.03", 17.8, {0, 0, 0, 0, 0, 0, 0.0035, 3.5e-4}, true));
  runs.push_back(run("wall_speed", 0.3, "d/tau", "wall_speed_0.3", 12.3, {0.36, 0.05, 0.83, 0.46, 0.43, 0.1, 0.0035, 3.5e-4}));
  runs.push_back(run("wall_speed", 1.0, "d/tau", "wall_speed_1", 11.2, {0.41, 1.2, 0.86, 0.46, 0.86, 0.2, 0.0035, 3.5e-4}));
  runs.push_back(run("replica", 1e-9, "d", "nudged_1", 12.4, {0.021, 0.03, 0.093, 0.12, 0.03, 0.05, 0, 0}));
  runs.push_back(run("replica", 1e-9, "d", "nudged_2", 12.6, {0.013, 0.02, 0.195, 0.20, 0.12, 0.02, 0, 0}));
  runs.push_back(run("replica", 1e-9, "d", "nudged_3", 12.5, {0.22, 0.1, 0.72, 0.42, 0.12, 0.08, 0, 0}));
  json failed = run("size", 200, "1", "size_200", 0.0, {});
  failed["status"] = "numerical failure: overlap 0.12 d above model.max_overlap at step 40211";
  failed.erase("wall_seconds");
  failed.erase("errors");
  runs.push_back(failed);

  json nudgedMax = {{"saturation_stress", 0.22}, {"min_saturation_stress", 0.1}, {"janssen_l", 0.72},
                    {"kappa", 0.42},             {"height_change_percent", 0.12}, {"max_overlap", 0.08}};
  return {{"study", "tradeoff"},
          {"complete", true},
          {"schema_version", 1},
          {"machine", {{"hardware_threads", 2}, {"threads", 1}}},
          {"base", {{"n", 800}, {"radius", {{"value", 4.0}, {"unit", "d"}}}, {"dt", {{"value", 1e-4}, {"unit", "tau"}}}}},
          {"quantities", quantities()},
          {"runs", runs},
          {"noise_floor", {{"nudged_max", nudgedMax}}},
          {"pareto", paretoFronts(runs)},
          {"recommendations", recommendations()}};
}

inline void write(const std::filesystem::path& dir, const json& r = result()) {
  std::ofstream(dir / "result.json") << r.dump(1);
}

}  // namespace tradeoff_fixture
