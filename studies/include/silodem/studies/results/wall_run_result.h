#pragma once
// What one wall run measured (wall_run.cpp; studies/SCHEMA.md, "runs[]" and "summary.runs[]"):
// its snapshots, its time series, the displacement statistics, and its headline numbers.
// One JSON pair per type, used by result.json, the checkpoints and the figures alike.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/snapshot_result.h"

namespace silodem::studies {

// Sampled every measure.series_interval: during the movement ("move") and the relaxation.
struct SeriesResult {
  std::vector<double> time, wallDistance, apparentMass, saturationStress, height, kineticEnergy;
  std::vector<std::string> phase;  // "move" or "relax", per sample
  size_t size() const { return time.size(); }
};

// delta z of the selected grains between two snapshots: a histogram and an (r, z) map.
struct DisplacementResult {
  std::string label, from, to;  // label: "movement" or "relaxation"
  double zInitialMin = kNoValue, zInitialMax = kNoValue;
  int64_t particles = 0;        // selected
  std::vector<double> histogramEdges;
  std::vector<int64_t> histogramCounts;
  std::vector<double> rEdges, zEdges;
  std::vector<std::vector<double>> meanDz;       // [z row][r column], d; NaN for empty bins
  std::vector<std::vector<int64_t>> mapCounts;
};

struct WallRunResult {
  std::string label, tag;
  double wallVelocity = kNoValue, moveTime = kNoValue, moveDistance = kNoValue, relaxTime = kNoValue;
  bool relaxedToThreshold = false;
  std::vector<SnapshotResult> snapshots;  // start, moving-1.., stop, relaxed
  std::vector<double> snapshotDistancesBeyondMove;
  SeriesResult series;
  std::vector<DisplacementResult> displacements;  // movement, relaxation
};

// The headline numbers of one run (made by runSummary from the run).
struct RunSummary {
  std::string label;
  double wallVelocity = kNoValue, moveDistance = kNoValue;
  double initialSaturationStress = kNoValue, minSaturationStress = kNoValue, minSaturationWallDistance = kNoValue;
  double stopSaturationStress = kNoValue, finalSaturationStress = kNoValue;
  double initialApparentMass = kNoValue, finalApparentMass = kNoValue;
  double finalKappa = kNoValue, finalL = kNoValue;  // the Janssen fit of the relaxed packing
  double heightChangePercent = kNoValue;            // %
};

// A headline number of a wall run: its key in JSON, its unit and where RunSummary keeps it.
struct HeadlineField {
  const char* key;
  const char* unit;
  double RunSummary::*member;
  const char* words;  // the number for people, as a report's row names it
};
// Every headline number of RunSummary, in the order of SCHEMA.md.
const std::vector<HeadlineField>& headlineFields();

// The headline numbers of a finished run: the minimum of the saturation stress while moving,
// and the start, stop and relaxed snapshots' values.
RunSummary runSummary(const WallRunResult& run);

nlohmann::json toJson(const SeriesResult& s);
SeriesResult seriesFromJson(const nlohmann::json& j);
nlohmann::json toJson(const DisplacementResult& d);
DisplacementResult displacementFromJson(const nlohmann::json& j);
nlohmann::json toJson(const WallRunResult& r);
WallRunResult wallRunFromJson(const nlohmann::json& j);
nlohmann::json toJson(const RunSummary& s);
RunSummary runSummaryFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
