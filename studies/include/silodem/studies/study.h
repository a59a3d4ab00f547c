#pragma once
// A whole study: make (or reuse) the packing, run every wall speed from it, write result.json.
// Resumable: the run folder holds a checkpoint (checkpoint.h) from which resumeStudy()
// continues to the same result.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/studies/checkpoint.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/results/study_result.h"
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
  bool checkpoints = true;   // write outDir/checkpoint.state every config.checkpoint_interval s
  nlohmann::json appData = nlohmann::json::object();  // kept in the checkpoint for the caller
};

// Runs the study described by `cfg` (validated) and writes
// outDir/result.json atomically (also after each wall speed, with "complete": false).
// While it runs, outDir/checkpoint.state holds its latest checkpoint: written at the start,
// between phases, and every cfg.checkpoint_interval s of wall time within them; removed when
// the study completes (replicas side by side: also one file a lane, see replicaLanes). Returns
// the final result. Throws StudyError / NumericalFailure (after
// which the last good checkpoint is still there) / StopRequested (after writing a checkpoint,
// when options.control.stopRequested said so) / StateFileError (a damaged or mismatched
// packing file: thrown before anything is written when the cached packing is the problem).
nlohmann::json runStudy(const StudyConfig& cfg, const StudyOptions& options);

// How many replicas run side by side: min(replicas_at_once, packing.replicas, threads). Lane l
// of them runs replicas l, l + lanes, ... on its share of the threads, checkpoints to
// <outDir>/checkpoint-lane<l+1>.state beside the study's checkpoint.state, and the result is
// bit for bit that of the replicas in a row.
int replicaLanes(const StudyConfig& cfg);

// Replica k of a study: its pour is seeded seed + k; everything else is the study's.
StudyConfig replicaConfig(const StudyConfig& cfg, int k);

// <outDir>/checkpoint.state
std::string checkpointPath(const std::string& outDir);

// The config a checkpoint was written with, read and validated again by this build. Throws
// StateFileError (naming `source`) if the checkpoint holds none or one this build reads
// differently, ConfigError if this build no longer accepts it.
ResolvedConfig checkpointConfig(const CheckpointData& checkpoint, const std::string& source);

// Continues the study of `checkpoint` (loaded from checkpointPath(options.outDir)) to the end:
// the same result.json numbers as the run never stopped, on the same thread count. An empty
// options.packingCache means the cache the run used. Throws as runStudy.
nlohmann::json resumeStudy(const CheckpointData& checkpoint, const StudyOptions& options);

// The packing file for this config in `cacheDir`, named by a hash of what shapes the packing.
std::string packingFile(const nlohmann::json& cfgJson, const std::string& cacheDir);
// A short hash of a resolved config (toJson): what tells one run's files from another's.
std::string configHash(const nlohmann::json& cfgJson);

// Throws StateFileError if `path` exists and is damaged or made by another config; returns its
// header, or null if there is no such file.
nlohmann::json checkPackingFile(const std::string& path, const nlohmann::json& cfgJson);

// The packing file for this config: reused when present and made by the same packing and
// model config, else poured and saved. Returns its path. `checkpoints` and `resume` are
// handed to pourPacking().
std::string ensurePacking(const StudyConfig& cfg, const nlohmann::json& cfgJson, const std::string& cacheDir,
                          const RunControl& control, std::optional<PourInfo>* pourInfo,
                          Checkpointer* checkpoints = nullptr, const PhaseResume* resume = nullptr);

}  // namespace silodem::studies
