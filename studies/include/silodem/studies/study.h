#pragma once
// A whole study: make (or reuse) the packing, run every wall speed from it, write result.json.
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/studies/run_control.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

struct Provenance {
  std::string version, commit, buildType;
};

struct StudyOptions {
  std::string outDir;        // the run folder; created if missing
  std::string packingCache;  // folder of cached packings (shared across runs); empty: outDir
  Provenance provenance;
  RunControl control;
};

// Runs the study described by `cfg` (its resolved JSON is `cfgJson`) and writes
// outDir/result.json atomically (also after each wall speed, with "complete": false).
// Returns the final result. Throws StudyError / NumericalFailure.
nlohmann::json runStudy(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options);

// The packing file for this config: reused when present and made by the same packing and
// model config, else poured and saved. Returns its path.
std::string ensurePacking(const StudyConfig& cfg, const nlohmann::json& cfgJson, const std::string& cacheDir,
                          const RunControl& control, nlohmann::json* pourInfo);

}  // namespace silodem::studies
