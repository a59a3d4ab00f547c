#include "silodem/studies/results/comparison.h"

#include <cmath>
#include <map>
#include <set>

#include "silodem/studies/json_units.h"

namespace silodem::studies {

using nlohmann::json;

namespace {

// Every leaf of a config as "section.key" -> value.
void leaves(const json& j, const std::string& prefix, std::map<std::string, json>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) leaves(v, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  out[prefix] = j;
}

ComparedNumber compared(const std::string& group, const std::string& key, const std::string& unit,
                        std::vector<ReplicaStat> stats) {
  ComparedNumber n;
  n.group = group;
  n.key = key;
  n.unit = unit;
  n.stats = std::move(stats);
  const ReplicaStat& a = n.stats.front();
  for (const ReplicaStat& b : n.stats) {
    const double d = b.mean - a.mean;
    const double s = std::sqrt(a.sem * a.sem + b.sem * b.sem);
    n.difference.push_back(&b == &a ? 0.0 : d);
    n.sigma.push_back(&b == &a ? kNoValue : s);
    n.z.push_back(&b == &a || !(s > 0) ? kNoValue : d / s);
  }
  return n;
}

}  // namespace

bool ComparedNumber::beyondTwoSigma() const {
  for (double v : z)
    if (std::fabs(v) > 2) return true;
  return false;
}

Comparison compareResults(const std::vector<std::string>& names, const std::vector<StudyResult>& results) {
  if (results.size() < 2 || names.size() != results.size())
    throw ResultFormatError("compare needs two or more results");
  Comparison c;
  c.study = results.front().study;
  c.names = names;
  for (size_t k = 1; k < results.size(); ++k)
    if (results[k].study != c.study)
      throw ResultFormatError(names[k] + " is a " + results[k].study + " study and " + names[0] + " a " + c.study +
                              " study: only results of one study kind compare");

  std::vector<std::map<std::string, json>> configs(results.size());
  std::set<std::string> keys;
  for (size_t k = 0; k < results.size(); ++k) {
    leaves(results[k].config, "", configs[k]);
    for (const auto& [key, v] : configs[k]) keys.insert(key);
  }
  for (const std::string& key : keys) {
    ConfigDifference d{key, {}};
    bool differs = false;
    for (const auto& cfg : configs) {
      auto it = cfg.find(key);
      d.values.push_back(it == cfg.end() ? json() : it->second);
      differs = differs || d.values.back() != d.values.front();
    }
    if (differs) c.config.push_back(std::move(d));
  }

  // The initial packings.
  for (const InitialField& f : initialFields()) {
    std::vector<ReplicaStat> stats;
    for (const StudyResult& r : results) stats.push_back(r.initial.*f.member);
    c.numbers.push_back(compared("initial packing", f.key, f.unit, std::move(stats)));
  }
  // Each wall speed of the first result that every result has.
  for (const SpeedSummary& s : results.front().speeds) {
    std::vector<const SpeedSummary*> match{&s};
    for (size_t k = 1; k < results.size(); ++k) {
      const SpeedSummary* m = nullptr;
      for (const SpeedSummary& t : results[k].speeds)
        if (t.wallVelocity == s.wallVelocity) m = &t;
      if (m) match.push_back(m);
    }
    if (match.size() != results.size()) {
      c.unmatched.push_back(s.label);
      continue;
    }
    const auto& fields = headlineFields();
    for (size_t f = 0; f < fields.size(); ++f) {
      std::vector<ReplicaStat> stats;
      for (const SpeedSummary* m : match) stats.push_back(m->headlines.at(f));
      c.numbers.push_back(compared(s.label, fields[f].key, fields[f].unit, std::move(stats)));
    }
  }
  return c;
}

json toJson(const Comparison& c) {
  json j = {{"schema_version", kResultSchemaVersion}, {"study", c.study}, {"results", c.names}};
  j["config_differences"] = json::array();
  for (const ConfigDifference& d : c.config) j["config_differences"].push_back({{"key", d.key}, {"values", d.values}});
  j["numbers"] = json::array();
  for (const ComparedNumber& n : c.numbers) {
    json e = {{"group", n.group}, {"key", n.key}, {"unit", n.unit}, {"beyond_two_sigma", n.beyondTwoSigma()}};
    e["results"] = json::array();
    for (size_t k = 0; k < n.stats.size(); ++k)
      e["results"].push_back({{"stat", toJson(n.stats[k], n.unit)},
                              {"difference", quantity(n.difference[k], n.unit)},
                              {"sigma", quantity(n.sigma[k], n.unit)},
                              {"z", quantity(n.z[k], "1")}});
    j["numbers"].push_back(std::move(e));
  }
  j["unmatched_speeds"] = c.unmatched;
  return j;
}

}  // namespace silodem::studies
