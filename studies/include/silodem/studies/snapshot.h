#pragma once
// A snapshot: the state of a run at one moment, kept (particles and contacts) for the
// displacement statistics and measured into the JSON of SCHEMA.md.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/engine/simulation.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

struct Snapshot {
  std::string label;
  double time = 0;          // tau since the run began
  double wallDistance = 0;  // d
  ParticleArrays particles;
  std::vector<ContactRecord> contacts;
  double z0 = 0, baseTop = 0, saturation = 0, apparentMass = 0;
  nlohmann::json json;      // the measured snapshot
};

// Measures the simulation's current state. `zInitial` (per particle, may be empty) goes to the
// CSV; the CSV is written to runDir/csvName and named relative to the result folder as csvRel.
Snapshot takeSnapshot(const Simulation& sim, const std::string& label, double time, double wallDistance,
                      const StudyConfig& cfg, const std::vector<double>& zInitial, const std::string& csvPath,
                      const std::string& csvRel);

// Cheap measurements for the time series: height, apparent mass, saturation stress.
struct SeriesPoint {
  double z0, apparentMass, saturation;
};
SeriesPoint measureSeriesPoint(const Simulation& sim, const StudyConfig& cfg);

// delta z between two snapshots: histogram and (r, z) map, as JSON.
nlohmann::json displacementJson(const Snapshot& from, const Snapshot& to, const std::string& label,
                                const StudyConfig& cfg);

}  // namespace silodem::studies
