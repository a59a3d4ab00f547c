#pragma once
// The result.json of the pour and sweep studies (study.cpp; studies/SCHEMA.md), typed. The
// study runner fills it, writes it and keeps it in its checkpoints through this one JSON pair;
// render reads it through the same. The config stays JSON: it has its own reader and writer
// (config_io.h), and the result keeps it as written.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/snapshot_result.h"
#include "silodem/studies/results/wall_run_result.h"

namespace silodem::studies {

// The version of result.json this build writes and reads. 2: typed results, "best_fit" in
// every snapshot, "summary.initial.best_fit".
inline constexpr int kResultSchemaVersion = 2;

struct ProvenanceResult {
  std::string version, commit, buildType, startTime;
  int threads = 0;
  // Set once the first wall run (or the study) has finished: endTime empty until then.
  std::string endTime;
  double wallSeconds = kNoValue, particleStepsPerSecond = kNoValue;
  int64_t particleSteps = 0;
  int resumes = 0;
};

// How the packing was poured (pour.h), as kept in the packing file's header.
struct PourInfo {
  int64_t baseGrains = 0, particleSteps = 0;
  double pourTime = kNoValue, settleTime = kNoValue, kineticEnergy = kNoValue, wallSeconds = kNoValue;
};

struct PackingResult {
  std::string file;  // the packing state file, absolute
  int64_t nMobile = 0, nBase = 0;
  std::optional<PourInfo> pour;  // absent for a packing file made without this record
  SnapshotResult snapshot;
};

struct StudyResult {
  int schemaVersion = kResultSchemaVersion;
  std::string study, preset;
  nlohmann::json config = nlohmann::json::object();
  bool complete = false;
  ProvenanceResult provenance;
  std::optional<PackingResult> packing;  // once poured
  std::vector<WallRunResult> runs;
  std::vector<RunSummary> summaries;     // one per run, in the same order
};

nlohmann::json toJson(const PourInfo& p);
PourInfo pourInfoFromJson(const nlohmann::json& j);
nlohmann::json toJson(const StudyResult& r);
// Throws ResultFormatError naming the defect, including a schema_version other than
// kResultSchemaVersion.
StudyResult studyResultFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
