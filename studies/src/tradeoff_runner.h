#pragma once
// Internal: how the tradeoff study (tradeoff.h) runs the points of its grid. It makes or reuses
// packings, runs each setting's replicas (each only once: a repeated setting and a resumed
// session take the finished ones), adds the model probes, and keeps result.json and the
// checkpoint current. Which settings there are is the grid's business (tradeoff.cpp).
#include <chrono>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/engine/simulation.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/results/tradeoff_result.h"
#include "silodem/studies/study.h"
#include "silodem/studies/study_config.h"
#include "tradeoff_probes.h"

namespace silodem::studies::detail {

// The state as a fresh start: time 0, the wall at rest.
EngineState restartedAtZero(EngineState st);

// One point of the grid.
struct TradeoffSettingSpec {
  std::string sweep;
  double value = 0;
  StudyConfig cfg;  // the full config the run uses
  const EngineState* packing = nullptr;
  std::string packingName;  // identifies the packing among runs (with the config: the run)
  double packingSeconds = 0;
  bool packingShared = true;  // the packing is the base packing (its cost not the run's)
  bool resettle = false;      // settle again under this model before moving the wall
  int replicas = 1;           // runs, from nudges firstNudge, firstNudge + 1, ...
  int firstNudge = 0;
  std::string tag;
};

class TradeoffRunner {
 public:
  // `from`: the checkpoint of an interrupted session of this config; its finished replicas are
  // taken as they are. Throws StateFileError when it does not hold a tradeoff's progress.
  TradeoffRunner(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options,
                 const CheckpointData* from);

  // The base setting: the config with the scene of cfg.tradeoff.
  StudyConfig baseConfig() const;

  // A packing from the shared cache (poured and saved there when missing): a resumed or
  // repeated tradeoff pours nothing twice. `info` describes it for the result, `seconds` is
  // what its pour cost. Throws StudyError when it cannot be made.
  EngineState packing(const StudyConfig& c, const std::string& name, TradeoffPacking* info, double* seconds);
  void addPacking(TradeoffPacking info) { packings_.push_back(std::move(info)); }

  // Runs the setting (as far as no earlier session did) and adds it to the result.
  void record(const TradeoffSettingSpec& s, bool reference, bool isBase);
  // Adds a setting that could not run because its packing could not be made.
  void recordPackingFailure(const std::string& sweep, double value, const std::string& tag, bool reference,
                            const std::string& why);

  // Between runs: writes the checkpoint; throws StopRequested after it when a stop was asked.
  void checkpoint();

  // The result so far, analysed; written to <out>/result.json by writeResult.
  TradeoffResult result(bool complete) const;
  void writeResult(bool complete) const;
  // The complete result, written; the checkpoint goes.
  TradeoffResult finish();

 private:
  RunControl sub(const std::string& what) const;
  TradeoffReplica runReplica(const TradeoffSettingSpec& s, int nudge, const std::string& tag);
  TradeoffRun runSetting(const TradeoffSettingSpec& s);
  Restitution restitutionFor(const StudyConfig& c);
  double driftFor(const StudyConfig& c, const EngineState& packing);
  void add(TradeoffRun run);
  void write(const TradeoffResult& r) const;
  void setStudy();
  double sessionSeconds() const;

  const StudyConfig& cfg_;
  const TradeoffConfig& t_;
  const nlohmann::json& cfgJson_;
  const StudyOptions& opt_;
  std::string cache_;
  std::string startTime_;
  double secondsBefore_ = 0;
  int resumes_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  Checkpointer cp_;
  std::vector<TradeoffRun> runs_;
  std::vector<TradeoffPacking> packings_;
  std::map<std::string, TradeoffReplica> done_;  // finished replica runs by key (this session's and resumed)
  std::map<std::string, std::string> firstTag_;  // setting key -> tag of the first run of it
  std::map<std::string, Restitution> restitution_;
  std::map<std::string, double> drift_;
};

}  // namespace silodem::studies::detail
