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

#include "silodem/studies/results/replica_stats.h"
#include "silodem/studies/results/snapshot_result.h"
#include "silodem/studies/results/wall_run_result.h"

namespace silodem::studies {

// The version of result.json this build writes and reads. 2: typed results, "best_fit" in
// every snapshot, replicas ("packings", "replica" in every run, statistics in "summary").
inline constexpr int kResultSchemaVersion = 2;

struct ProvenanceResult {
  std::string version, commit, buildType, startTime;
  int threads = 0;
  // Set once the first wall run (or the study) has finished: endTime empty until then.
  std::string endTime;
  double wallSeconds = kNoValue, particleStepsPerSecond = kNoValue;
  int64_t particleSteps = 0;
  int resumes = 0;
  // The engine that ran the steps: "silodem", or "LAMMPS" for a run imported from LAMMPS's
  // dumps (lammps_import.h), with its version line, its MPI ranks and the export folder.
  std::string engine = "silodem", engineVersion;
  std::string pouredBy = "silodem";  // an import: who poured its packings, "silodem" or "lammps"
  int ranks = 0;
  std::string source;
  int replicasSideBySide = 1;  // replicas that ran at once, sharing the threads (study.h)
};

// How the packing was poured (pour.h), as kept in the packing file's header.
struct PourInfo {
  int64_t baseGrains = 0, particleSteps = 0;
  double pourTime = kNoValue, settleTime = kNoValue, kineticEnergy = kNoValue, wallSeconds = kNoValue;
};

struct PackingResult {
  int replica = 0;
  uint64_t seed = 0;
  std::string file;  // the packing state file, absolute
  int64_t nMobile = 0, nBase = 0;
  std::optional<PourInfo> pour;  // absent for a packing file made without this record
  SnapshotResult snapshot;
};

// The initial packings' headline numbers over the replicas.
struct InitialSummary {
  ReplicaStat saturationStress, height, apparentMass, packingFraction;
  ReplicaStat janssenKappa, janssenL, vanelClementKappa, vanelClementL, vanelClementA;
  std::vector<std::string> bestFit;  // per replica
};
InitialSummary summarizeInitial(const std::vector<PackingResult>& packings);

// Each number of InitialSummary: its key in JSON, its unit and its member, in SCHEMA.md's order.
struct InitialField {
  const char* key;
  const char* unit;
  ReplicaStat InitialSummary::*member;
  double (*of)(const SnapshotResult&);  // the number in one packing's snapshot (NaN: none)
};
const std::vector<InitialField>& initialFields();

// The paper's claims beside ours (paper_comparison.h): one row a claim.
struct PaperRow {
  std::string claim, paper, ours, verdict, reason;
};
struct PaperComparison {
  std::string scale;  // "N = 3000, R = 5 d, 2 replicas (the paper: N = 50000, R = 10 d, one packing)"
  std::vector<PaperRow> rows;
};

struct StudyResult {
  int schemaVersion = kResultSchemaVersion;
  std::string study, preset;
  nlohmann::json config = nlohmann::json::object();
  bool complete = false;
  ProvenanceResult provenance;
  int replicas = 1;                      // K, as configured
  std::vector<PackingResult> packings;   // one per replica poured so far, in replica order
  std::vector<WallRunResult> runs;       // replica by replica, each over every wall speed
  std::vector<int> runReplica;           // the replica of each run
  std::vector<RunSummary> summaries;     // one per run, in the same order
  // Derived from the runs of finished replicas (summarize()), written for readers.
  InitialSummary initial;
  std::vector<SpeedSummary> speeds;      // one per wall speed
  std::vector<SeriesBand> bands;         // one per wall speed
  PaperComparison paper;
  // The runs of `replica` (pointers into runs), in speed order.
  std::vector<const WallRunResult*> runsOf(int replica) const;
};

// Fills initial, speeds, bands and the comparison with the paper from the packings and runs. Speeds are matched by their
// position within each replica; a replica whose runs are not all done is left out.
void summarize(StudyResult& r);

// Also the tradeoff's (tradeoff_result.h).
nlohmann::json toJson(const ProvenanceResult& p);
ProvenanceResult provenanceFromJson(const nlohmann::json& j);
nlohmann::json toJson(const PourInfo& p);
PourInfo pourInfoFromJson(const nlohmann::json& j);
nlohmann::json toJson(const StudyResult& r);
// Throws ResultFormatError naming the defect, including a schema_version other than
// kResultSchemaVersion.
StudyResult studyResultFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
