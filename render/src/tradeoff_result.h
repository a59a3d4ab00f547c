#pragma once
// Internal: the result.json of the `tradeoff` study (studies/src/tradeoff.cpp: one setting varied
// at a time, the error of each measured quantity against the most accurate setting of the sweep,
// and the cost of each run) read into plain structs. Lenient like study_result.h: a missing or
// malformed piece becomes NaN / empty, never an exception.

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "study_result.h"

namespace silodem::render::detail {

struct TradeoffQuantity {
  std::string key, unit, label;
  std::string errorDefinition;  // e.g. "|x - x_ref| / |x_ref|", or "the value itself"
  bool errorIsValue() const { return errorDefinition == "the value itself"; }
};

struct TradeoffRun {
  std::string sweep, tag, unit;
  double value = kNaN;
  std::string status;     // "ok", or why the run failed; "" when the file does not say
  bool reference = false; // the most accurate setting of its sweep: its errors are 0
  std::string sameRunAs;  // set when the run repeats another run's settings (not run again)
  double wallSeconds = kNaN, particleStepsPerSecond = kNaN;
  // Per quantity key; NaN for null. error_uncertainty is a 1-sigma from replicas, often absent.
  std::map<std::string, double> errors, errorUncertainty;

  bool failed() const { return !status.empty() && status != "ok"; }
  bool duplicate() const { return !sameRunAs.empty(); }
  double error(const std::string& key) const;
  double uncertainty(const std::string& key) const;
};

struct ParetoFrontPoint {
  std::string tag;
  double wallSeconds = kNaN, error = kNaN;
};

struct TradeoffResult {
  int schemaVersion = 0;
  bool complete = false;
  nlohmann::json machine, base;
  // In the file's order; when the file lists none, the keys met in the runs' errors.
  std::vector<TradeoffQuantity> quantities;
  std::vector<TradeoffRun> runs;
  std::map<std::string, double> noiseFloor;  // noise_floor.nudged_max: the replicas' largest error
  std::map<std::string, std::vector<ParetoFrontPoint>> pareto;
  std::vector<std::string> recommendations;
};

TradeoffResult tradeoffResultFrom(const nlohmann::json& result);

}  // namespace silodem::render::detail
