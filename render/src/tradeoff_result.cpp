#include "tradeoff_result.h"

#include <algorithm>

using nlohmann::json;

namespace silodem::render::detail {

namespace {

// An object of numbers (or quantities, or nulls) by key.
std::map<std::string, double> numbersByKey(const json& j) {
  std::map<std::string, double> out;
  if (!j.is_object()) return out;
  for (const auto& [k, v] : j.items()) out[k] = number(v);
  return out;
}

double lookup(const std::map<std::string, double>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? kNaN : it->second;
}

TradeoffRun tradeoffRun(const json& j) {
  TradeoffRun r;
  r.sweep = text(member(j, "sweep"));
  r.tag = text(member(j, "tag"));
  r.unit = text(member(j, "unit"));
  r.value = number(member(j, "value"));
  r.status = text(member(j, "status"));
  r.reference = flag(member(j, "reference"));
  r.sameRunAs = text(member(j, "same_run_as"));
  r.wallSeconds = number(member(j, "wall_seconds"));
  r.particleStepsPerSecond = number(member(j, "particle_steps_per_second"));
  r.errors = numbersByKey(member(j, "errors"));
  r.errorUncertainty = numbersByKey(member(j, "error_uncertainty"));
  return r;
}

}  // namespace

double TradeoffRun::error(const std::string& key) const { return lookup(errors, key); }

double TradeoffRun::uncertainty(const std::string& key) const { return lookup(errorUncertainty, key); }

TradeoffResult tradeoffResultFrom(const json& j) {
  TradeoffResult r;
  const json& version = member(j, "schema_version");
  r.schemaVersion = version.is_number_integer() ? version.get<int>() : 0;
  r.complete = flag(member(j, "complete"));
  r.machine = member(j, "machine");
  r.base = member(j, "base");

  if (member(j, "runs").is_array())
    for (const json& run : member(j, "runs"))
      if (run.is_object()) r.runs.push_back(tradeoffRun(run));

  if (member(j, "quantities").is_array())
    for (const json& q : member(j, "quantities")) {
      TradeoffQuantity t{text(member(q, "key")), text(member(q, "unit")), text(member(q, "label")),
                         text(member(q, "error"))};
      if (!t.key.empty()) r.quantities.push_back(t);
    }
  if (r.quantities.empty())
    for (const TradeoffRun& run : r.runs)
      for (const auto& [key, e] : run.errors)
        if (std::none_of(r.quantities.begin(), r.quantities.end(),
                         [&](const TradeoffQuantity& q) { return q.key == key; }))
          r.quantities.push_back({key, "", key, ""});

  r.noiseFloor = numbersByKey(member(member(j, "noise_floor"), "nudged_max"));

  const json& pareto = member(j, "pareto");
  if (pareto.is_object())
    for (const auto& [key, front] : pareto.items()) {
      if (!front.is_array()) continue;
      std::vector<ParetoFrontPoint>& points = r.pareto[key];
      for (const json& p : front)
        points.push_back({text(member(p, "tag")), number(member(p, "wall_seconds")), number(member(p, "error"))});
    }

  if (member(j, "recommendations").is_array())
    for (const json& line : member(j, "recommendations"))
      if (line.is_string()) r.recommendations.push_back(line.get<std::string>());
  return r;
}

}  // namespace silodem::render::detail
