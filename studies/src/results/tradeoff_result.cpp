#include "silodem/studies/results/tradeoff_result.h"

#include "silodem/studies/json_units.h"
#include "silodem/studies/results/tradeoff_quantities.h"

namespace silodem::studies {

using nlohmann::json;

namespace {

const char* kCostNote =
    "wall_seconds: one run (the mean over replicas) of the wall movement and relaxation (and the re-settling of a "
    "softer model); packing_seconds: the pour that made its packing (shared packings are made once); "
    "particle-steps count every particle, mobile and base";

json orNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json valuesJson(const QuantityValues& v) {
  json j = json::object();
  for (const auto& [key, x] : v) j[key] = orNull(x);
  return j;
}

// An object of numbers (or nulls) by quantity key.
QuantityValues valuesFrom(const json& j, const char* key) {
  const json& o = j.at(key);
  if (!o.is_object()) throw ResultFormatError(std::string("\"") + key + "\" is not an object");
  QuantityValues v;
  for (const auto& [k, x] : o.items()) v[k] = readQuantity(o, k.c_str());
  return v;
}

// The elements of the array j[key], each read by `read`, with the index in any error.
template <class T, class F>
std::vector<T> listFrom(const json& j, const char* key, F read) {
  const json& a = j.at(key);
  if (!a.is_array()) throw ResultFormatError(std::string("\"") + key + "\" is not an array");
  std::vector<T> out;
  for (size_t k = 0; k < a.size(); ++k)
    out.push_back(readingPart(std::string(key) + "[" + std::to_string(k) + "]", [&] { return read(a[k]); }));
  return out;
}

json toJson(const TradeoffQuantity& q) {
  return {{"key", q.key}, {"unit", q.unit}, {"label", q.label}, {"error", q.error},
          {"divided_by_R_in_size_sweep", q.dividedByRInSizeSweep}};
}

TradeoffQuantity quantityFromJson(const json& j) {
  return {readMember<std::string>(j, "key"), readMember<std::string>(j, "unit"), readMember<std::string>(j, "label"),
          readMember<std::string>(j, "error"), readMember<bool>(j, "divided_by_R_in_size_sweep")};
}

TradeoffBase baseFromJson(const json& j) {
  TradeoffBase b;
  b.n = readMember<int>(j, "n");
  b.radius = readQuantity(j, "radius");
  b.dt = readQuantity(j, "dt");
  b.kn = readQuantity(j, "kn");
  b.gammaN = readQuantity(j, "gamma_n");
  b.skin = readQuantity(j, "skin");
  b.wallSpeed = readQuantity(j, "wall_speed");
  b.moveDistance = readQuantity(j, "move_distance");
  b.settleThreshold = readQuantity(j, "settle_threshold");
  b.relaxMaxTime = readQuantity(j, "relax_max_time");
  b.replicas = readMember<int>(j, "replicas");
  b.seed = readMember<uint64_t>(j, "seed");
  return b;
}

json toJson(const TradeoffPacking& p) {
  json j = {{"name", p.name},
            {"file", p.file},
            {"particles", p.particles},
            {"pour", p.pour ? toJson(*p.pour) : json::object()}};
  if (p.settledOnTo) j["settled_on_to"] = quantity(*p.settledOnTo, "mgd");
  if (p.settleSeconds) j["settle_seconds"] = quantity(*p.settleSeconds, "s");
  return j;
}

TradeoffPacking packingFromJson(const json& j) {
  TradeoffPacking p;
  p.name = readMember<std::string>(j, "name");
  p.file = readMember<std::string>(j, "file");
  p.particles = readMember<int64_t>(j, "particles");
  const json& pour = j.at("pour");
  if (!pour.empty()) p.pour = readingPart("pour", [&] { return pourInfoFromJson(pour); });
  if (j.contains("settled_on_to")) p.settledOnTo = readQuantity(j, "settled_on_to");
  if (j.contains("settle_seconds")) p.settleSeconds = readQuantity(j, "settle_seconds");
  return p;
}

// One object: each replica run's errors by its tag, beside "nudged_max" and "nudged_rms".
json toJson(const TradeoffNoiseFloor& f) {
  json j = json::object();
  for (const auto& [tag, errors] : f.replicaErrors) j[tag] = valuesJson(errors);
  j["nudged_max"] = valuesJson(f.nudgedMax);
  j["nudged_rms"] = valuesJson(f.nudgedRms);
  return j;
}

TradeoffNoiseFloor noiseFloorFromJson(const json& j) {
  if (!j.is_object()) throw ResultFormatError("not an object");
  TradeoffNoiseFloor f;
  for (const auto& [key, v] : j.items()) {
    if (key == "nudged_max") f.nudgedMax = valuesFrom(j, "nudged_max");
    else if (key == "nudged_rms") f.nudgedRms = valuesFrom(j, "nudged_rms");
    else f.replicaErrors[key] = valuesFrom(j, key.c_str());
  }
  return f;
}

json toJson(const TradeoffParetoPoint& p) {
  return {{"tag", p.tag}, {"wall_seconds", orNull(p.wallSeconds)}, {"error", orNull(p.error)}};
}

TradeoffParetoPoint paretoPointFromJson(const json& j) {
  return {readMember<std::string>(j, "tag"), readQuantity(j, "wall_seconds"), readQuantity(j, "error")};
}

template <class T>
json listJson(const std::vector<T>& v) {
  json a = json::array();
  for (const T& x : v) a.push_back(toJson(x));
  return a;
}

}  // namespace

double valueAt(const QuantityValues& values, const std::string& key) {
  auto it = values.find(key);
  return it == values.end() ? kNoValue : it->second;
}

bool TradeoffQuantity::errorIsValue() const { return error == kErrorIsValue; }

// ---- The machine and the base setting -------------------------------------------------------

json toJson(const TradeoffBase& b) {
  return {{"n", b.n},
          {"radius", quantity(b.radius, "d")},
          {"dt", quantity(b.dt, "tau")},
          {"kn", quantity(b.kn, "mg/d")},
          {"gamma_n", quantity(b.gammaN, "sqrt(g/d)")},
          {"skin", quantity(b.skin, "d")},
          {"wall_speed", quantity(b.wallSpeed, "d/tau")},
          {"move_distance", quantity(b.moveDistance, "d")},
          {"settle_threshold", quantity(b.settleThreshold, "mgd")},
          {"relax_max_time", quantity(b.relaxMaxTime, "tau")},
          {"replicas", b.replicas},
          {"seed", b.seed}};
}

json toJson(const TradeoffMachine& m) { return {{"hardware_threads", m.hardwareThreads}, {"threads", m.threads}}; }

// ---- A replica ------------------------------------------------------------------------------

json toJson(const TradeoffReplica& r) {
  json j = {{"nudge", r.nudge}, {"key", r.key}, {"status", r.status}};
  if (r.resettle) j["resettle"] = {{"settled", r.resettle->settled}, {"time", quantity(r.resettle->time, "tau")}};
  if (!r.ok()) return j;
  j["wall_seconds"] = orNull(r.wallSeconds);
  j["particle_steps"] = r.particleSteps;
  j["relaxed_to_threshold"] = r.relaxedToThreshold;
  j["relax_time"] = quantity(r.relaxTime, "tau");
  j["results"] = valuesJson(r.results);
  return j;
}

TradeoffReplica tradeoffReplicaFromJson(const json& j) {
  TradeoffReplica r;
  r.nudge = readMember<int>(j, "nudge");
  r.key = readMember<std::string>(j, "key");
  r.status = readMember<std::string>(j, "status");
  if (j.contains("resettle"))
    r.resettle = readingPart("resettle", [&] {
      return TradeoffResettle{readMember<bool>(j["resettle"], "settled"), readQuantity(j["resettle"], "time")};
    });
  if (!r.ok()) return r;
  r.wallSeconds = readQuantity(j, "wall_seconds");
  r.particleSteps = readMember<int64_t>(j, "particle_steps");
  r.relaxedToThreshold = readMember<bool>(j, "relaxed_to_threshold");
  r.relaxTime = readQuantity(j, "relax_time");
  r.results = valuesFrom(j, "results");
  return r;
}

// ---- A run ----------------------------------------------------------------------------------

json toJson(const TradeoffRun& r) {
  json j = {{"sweep", r.sweep},
            {"value", orNull(r.value)},
            {"unit", r.unit},
            {"tag", r.tag},
            {"reference", r.reference},
            {"is_base", r.isBase},
            {"status", r.status},
            {"replicas", listJson(r.replicas)},
            {"errors", valuesJson(r.errors)},
            {"error_uncertainty", valuesJson(r.errorUncertainty)},
            {"errors_relative_to", r.errorsRelativeTo.empty() ? json(nullptr) : json(r.errorsRelativeTo)}};
  if (r.setting) {
    const TradeoffModel& m = r.setting->model;
    const TradeoffScene& s = r.setting->scene;
    j["model"] = {{"dt", quantity(m.dt, "tau")},
                  {"kn", quantity(m.kn, "mg/d")},
                  {"kt", quantity(m.kt, "mg/d")},
                  {"gamma_n", quantity(m.gammaN, "sqrt(g/d)")},
                  {"skin", quantity(m.skin, "d")}};
    j["scene"] = {{"n", s.n},
                  {"radius", quantity(s.radius, "d")},
                  {"wall_speed", quantity(s.wallSpeed, "d/tau")},
                  {"move_distance", quantity(s.moveDistance, "d")},
                  {"settle_threshold", quantity(s.settleThreshold, "mgd")},
                  {"relax_threshold", quantity(s.relaxThreshold, "mgd")}};
    j["packing_seconds"] = quantity(r.setting->packingSeconds, "s");
    j["packing_shared"] = r.setting->packingShared;
  }
  if (r.duplicate()) j["same_run_as"] = r.sameRunAs;
  if (!r.ok()) return j;
  j["wall_seconds"] = quantity(r.wallSeconds, "s");
  j["particle_steps"] = r.particleSteps;
  j["particle_steps_per_second"] = quantity(r.particleStepsPerSecond, "1/s");
  j["relaxed_to_threshold"] = r.relaxedToThreshold;
  json& res = j["results"] = json::object();
  for (const auto& [key, v] : r.results) res[key] = quantity(v, tradeoffResultUnit(key));
  // A single impact's restitution depends on where within a step it begins: the spread over
  // 16 phases is what one collision may get.
  res["restitution_phase_range"] = {{"values", {orNull(r.restitutionMin), orNull(r.restitutionMax)}}, {"unit", "1"}};
  j["results_sem"] = valuesJson(r.resultsSem);
  return j;
}

TradeoffRun tradeoffRunFromJson(const json& j) {
  TradeoffRun r;
  r.sweep = readMember<std::string>(j, "sweep");
  r.value = readQuantity(j, "value");
  r.unit = readMember<std::string>(j, "unit");
  r.tag = readMember<std::string>(j, "tag");
  r.reference = readMember<bool>(j, "reference");
  r.isBase = readMember<bool>(j, "is_base");
  r.status = readMember<std::string>(j, "status");
  r.replicas = listFrom<TradeoffReplica>(j, "replicas", tradeoffReplicaFromJson);
  r.errors = valuesFrom(j, "errors");
  r.errorUncertainty = valuesFrom(j, "error_uncertainty");
  const json& relativeTo = j.at("errors_relative_to");
  r.errorsRelativeTo = relativeTo.is_null() ? "" : readMember<std::string>(j, "errors_relative_to");
  if (j.contains("model")) {
    TradeoffSetting s;
    s.model = readingPart("model", [&] {
      const json& m = j["model"];
      return TradeoffModel{readQuantity(m, "dt"), readQuantity(m, "kn"), readQuantity(m, "kt"),
                           readQuantity(m, "gamma_n"), readQuantity(m, "skin")};
    });
    s.scene = readingPart("scene", [&] {
      const json& sc = j.at("scene");
      return TradeoffScene{readMember<int>(sc, "n"),
                           readQuantity(sc, "radius"),
                           readQuantity(sc, "wall_speed"),
                           readQuantity(sc, "move_distance"),
                           readQuantity(sc, "settle_threshold"),
                           readQuantity(sc, "relax_threshold")};
    });
    s.packingSeconds = readQuantity(j, "packing_seconds");
    s.packingShared = readMember<bool>(j, "packing_shared");
    r.setting = s;
  }
  if (j.contains("same_run_as")) r.sameRunAs = readMember<std::string>(j, "same_run_as");
  if (!r.ok()) return r;
  r.wallSeconds = readQuantity(j, "wall_seconds");
  r.particleSteps = readMember<int64_t>(j, "particle_steps");
  r.particleStepsPerSecond = readQuantity(j, "particle_steps_per_second");
  r.relaxedToThreshold = readMember<bool>(j, "relaxed_to_threshold");
  const json& res = j.at("results");
  if (!res.is_object()) throw ResultFormatError("\"results\" is not an object");
  for (auto it = res.begin(); it != res.end(); ++it) {
    const std::string key = it.key();
    if (key != "restitution_phase_range") {
      r.results[key] = readingPart("results", [&] { return readQuantity(res, key.c_str()); });
      continue;
    }
    const std::vector<double> range =
        readingPart("results", [&] { return readQuantities(res, "restitution_phase_range"); });
    if (range.size() != 2) throw ResultFormatError("results.restitution_phase_range: not two numbers");
    r.restitutionMin = range[0];
    r.restitutionMax = range[1];
  }
  r.resultsSem = valuesFrom(j, "results_sem");
  return r;
}

// ---- The whole result -----------------------------------------------------------------------

json toJson(const TradeoffResult& r) {
  json pareto = json::object();
  for (const auto& [key, front] : r.pareto) pareto[key] = listJson(front);
  return {{"schema_version", r.schemaVersion},
          {"study", "tradeoff"},
          {"preset", r.preset},
          {"config", r.config},
          {"complete", r.complete},
          {"provenance", toJson(r.provenance)},
          {"machine", toJson(r.machine)},
          {"base", toJson(r.base)},
          {"quantities", listJson(r.quantities)},
          {"cost", kCostNote},
          {"packings", listJson(r.packings)},
          {"runs", listJson(r.runs)},
          {"noise_floor", toJson(r.noiseFloor)},
          {"pareto", pareto},
          {"recommendations", r.recommendations}};
}

TradeoffResult tradeoffResultFromJson(const json& j) {
  if (!j.is_object()) throw ResultFormatError("the result is not a JSON object");
  if (j.value("study", json()) != "tradeoff")
    throw ResultFormatError("not a tradeoff result (its \"study\" is " +
                            (j.contains("study") ? j["study"].dump() : std::string("missing")) + ")");
  if (!j.contains("schema_version") || !j["schema_version"].is_number_integer())
    throw ResultFormatError("it has no schema_version; this build reads version " +
                            std::to_string(kResultSchemaVersion));
  TradeoffResult r;
  r.schemaVersion = j["schema_version"].get<int>();
  if (r.schemaVersion != kResultSchemaVersion)
    throw ResultFormatError("schema_version " + std::to_string(r.schemaVersion) + " is not the version " +
                            std::to_string(kResultSchemaVersion) + " this build reads; re-run the study");
  r.preset = readMember<std::string>(j, "preset");
  r.config = readMember<json>(j, "config");
  r.complete = readMember<bool>(j, "complete");
  r.provenance = readingPart("provenance", [&] { return provenanceFromJson(j.at("provenance")); });
  r.machine = readingPart("machine", [&] {
    const json& m = j.at("machine");
    return TradeoffMachine{readMember<int64_t>(m, "hardware_threads"), readMember<int>(m, "threads")};
  });
  r.base = readingPart("base", [&] { return baseFromJson(j.at("base")); });
  r.quantities = listFrom<TradeoffQuantity>(j, "quantities", quantityFromJson);
  r.packings = listFrom<TradeoffPacking>(j, "packings", packingFromJson);
  r.runs = listFrom<TradeoffRun>(j, "runs", tradeoffRunFromJson);
  r.noiseFloor = readingPart("noise_floor", [&] { return noiseFloorFromJson(j.at("noise_floor")); });
  r.pareto = readingPart("pareto", [&] {
    const json& p = j.at("pareto");
    if (!p.is_object()) throw ResultFormatError("not an object");
    std::map<std::string, std::vector<TradeoffParetoPoint>> out;
    for (const auto& [key, front] : p.items())
      out[key] = listFrom<TradeoffParetoPoint>(p, key.c_str(), paretoPointFromJson);
    return out;
  });
  r.recommendations = readMember<std::vector<std::string>>(j, "recommendations");
  return r;
}

}  // namespace silodem::studies
