#pragma once
// The `tradeoff` study's result (tradeoff.h) as structs, with one JSON pair: result.json and the
// tradeoff's checkpoint are written through toJson, and render and a resumed tradeoff read them
// back through the FromJson readers. studies/SCHEMA.md describes the JSON. A number without a
// value (a fit that failed, an error without a reference) is NaN here and null in the JSON.
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/study_result.h"

namespace silodem::studies {

// A value that is not finite counts as none, as in the JSON (null).
inline double finiteOrNoValue(double v) { return std::isfinite(v) ? v : kNoValue; }

// Values by quantity key (tradeoff_quantities.h); NaN: no value.
using QuantityValues = std::map<std::string, double>;

// NaN for a key that is missing.
double valueAt(const QuantityValues& values, const std::string& key);

struct TradeoffResettle {
  bool settled = false;
  double time = kNoValue;  // tau
};

// One run of a setting: its packing nudged by the nudge-th random 1e-9 d move (0: none).
struct TradeoffReplica {
  int nudge = 0;
  // What decides the run's outcome (model, scene, packing, nudge): a resumed tradeoff takes a
  // finished replica of the same key as it is.
  std::string key;
  std::string status;  // "ok", or why not; the members below are for "ok" only
  std::optional<TradeoffResettle> resettle;  // the packing was settled again under this model
  double wallSeconds = kNoValue;
  int64_t particleSteps = 0;
  bool relaxedToThreshold = false;
  double relaxTime = kNoValue;  // tau
  QuantityValues results;       // the headline quantities measured in the run, and the extras

  bool ok() const { return status == "ok"; }
};

struct TradeoffModel {
  double dt = kNoValue, kn = kNoValue, kt = kNoValue, gammaN = kNoValue, skin = kNoValue;
};

struct TradeoffScene {
  int n = 0;
  double radius = kNoValue, wallSpeed = kNoValue, moveDistance = kNoValue;
  double settleThreshold = kNoValue, relaxThreshold = kNoValue;
};

// What a setting ran: absent from a setting whose packing could not be made.
struct TradeoffSetting {
  TradeoffModel model;
  TradeoffScene scene;
  double packingSeconds = kNoValue;  // what its packing cost
  bool packingShared = true;         // the base packing, made once for many settings
};

// One point of the grid: a setting, run `replicas.size()` times.
struct TradeoffRun {
  std::string sweep;  // base, dt, kn, skin, settle_threshold, size, wall_speed, replica
  double value = kNoValue;
  std::string unit;
  std::string tag;
  bool reference = false;  // the most accurate setting of its sweep
  bool isBase = false;
  std::string status;      // "ok" (every replica ok), or why not
  std::optional<TradeoffSetting> setting;
  std::string sameRunAs;   // the tag of an earlier run with the same setting; empty: none
  std::vector<TradeoffReplica> replicas;

  // Over the replicas; "ok" runs only.
  double wallSeconds = kNoValue;  // one run: the mean over the replicas
  int64_t particleSteps = 0;
  double particleStepsPerSecond = kNoValue;
  bool relaxedToThreshold = false;
  QuantityValues results;     // replica means, and restitution and energy_drift of the model
  QuantityValues resultsSem;  // their standard errors
  double restitutionMin = kNoValue, restitutionMax = kNoValue;  // over 16 impact phases

  // Against the reference of its sweep (tradeoff_analysis.h).
  QuantityValues errors, errorUncertainty;
  std::string errorsRelativeTo;  // its tag; empty: no reference

  bool ok() const { return status == "ok"; }
  bool duplicate() const { return !sameRunAs.empty(); }
  double error(const std::string& key) const { return valueAt(errors, key); }
  double uncertainty(const std::string& key) const { return valueAt(errorUncertainty, key); }
};

// An entry of result.json's "quantities": a headline quantity as the file describes it.
struct TradeoffQuantity {
  std::string key, unit, label;
  std::string error;  // how it is taken: kErrorIsValue or kErrorIsRelative
  bool dividedByRInSizeSweep = false;

  bool errorIsValue() const;
};

struct TradeoffMachine {
  int64_t hardwareThreads = 0;
  int threads = 0;
};

// The base setting every sweep varies one thing of.
struct TradeoffBase {
  int n = 0;
  double radius = kNoValue, dt = kNoValue, kn = kNoValue, gammaN = kNoValue, skin = kNoValue;
  double wallSpeed = kNoValue, moveDistance = kNoValue, settleThreshold = kNoValue, relaxMaxTime = kNoValue;
  int replicas = 1;
  uint64_t seed = 0;
};

struct TradeoffPacking {
  std::string name, file;
  int64_t particles = 0;
  std::optional<PourInfo> pour;  // absent for a packing file made without this record
  // The base packing only: the threshold the pour was settled on to, and what that took (s).
  std::optional<double> settledOnTo, settleSeconds;
};

struct TradeoffNoiseFloor {
  std::map<std::string, QuantityValues> replicaErrors;  // by replica run tag
  QuantityValues nudgedMax, nudgedRms;  // the largest and rms error of one nudged run
};

struct TradeoffParetoPoint {
  std::string tag;
  double wallSeconds = kNoValue, error = kNoValue;
};

struct TradeoffResult {
  int schemaVersion = kResultSchemaVersion;
  std::string preset;
  nlohmann::json config;  // the resolved config (config_io.h)
  bool complete = false;
  // particle_steps: of every distinct replica run and every pour the runs stand on.
  ProvenanceResult provenance;
  TradeoffMachine machine;
  TradeoffBase base;
  std::vector<TradeoffQuantity> quantities;
  std::vector<TradeoffPacking> packings;
  std::vector<TradeoffRun> runs;
  TradeoffNoiseFloor noiseFloor;
  std::map<std::string, std::vector<TradeoffParetoPoint>> pareto;  // by quantity key
  std::vector<std::string> recommendations;
};

nlohmann::json toJson(const TradeoffMachine& m);
nlohmann::json toJson(const TradeoffBase& b);
// A replica as the checkpoint keeps it and result.json lists it under its run.
nlohmann::json toJson(const TradeoffReplica& r);
TradeoffReplica tradeoffReplicaFromJson(const nlohmann::json& j);
nlohmann::json toJson(const TradeoffRun& r);
TradeoffRun tradeoffRunFromJson(const nlohmann::json& j);
nlohmann::json toJson(const TradeoffResult& r);
// Throws ResultFormatError naming the defect: a study other than "tradeoff", a schema_version
// other than kResultSchemaVersion, a piece missing or of the wrong type.
TradeoffResult tradeoffResultFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
