#pragma once
// A snapshot: the state of a run at one moment, kept (particles and contacts) for the
// displacement statistics, and what was measured on it (results/snapshot_result.h).
#include <string>
#include <vector>

#include "silodem/engine/simulation.h"
#include "silodem/studies/measurements.h"
#include "silodem/studies/results/snapshot_result.h"
#include "silodem/studies/results/wall_run_result.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

struct Snapshot {
  SnapshotResult measured;
  ParticleArrays particles;
  std::vector<ContactRecord> contacts;
};

// Measures the simulation's current state. `zInitial` (per particle, may be empty) goes to the
// CSV; the CSV is written to runDir/csvName and named relative to the result folder as csvRel.
// Beside it goes the snapshot's contact network, contactCsvPath(csvPath).
Snapshot takeSnapshot(const Simulation& sim, const std::string& label, double time, double wallDistance,
                      const StudyConfig& cfg, const std::vector<double>& zInitial, const std::string& csvPath,
                      const std::string& csvRel);

// One state to measure, from an engine or read from another code's dumps (lammps_import.h).
struct SnapshotState {
  ParticleArrays particles;
  std::vector<ContactRecord> contacts;
  double kineticEnergyPerParticle = 0;  // mobile grains, translational + rotational, mgd
  double maxOverlap = 0;                // d
};
// takeSnapshot's measurements on a given state of the scene `scene`.
Snapshot measureSnapshot(SnapshotState state, const SceneConfig& scene, const std::string& label, double time,
                         double wallDistance, const StudyConfig& cfg, const std::vector<double>& zInitial,
                         const std::string& csvPath, const std::string& csvRel);

// Cheap measurements for the time series: height, apparent mass, saturation stress.
struct SeriesPoint {
  double z0, apparentMass, saturation;
};
SeriesPoint measureSeriesPoint(const Simulation& sim, const StudyConfig& cfg);
// The same on a state, with its apparent mass measured elsewhere (the engine's base load, or
// apparentMass() of the same view).
SeriesPoint measureSeriesPoint(const SnapshotView& v, const StudyConfig& cfg, double apparentMassValue);

// Appends one sample to a run's series.
void appendSeriesSample(SeriesResult& s, double time, double wallDistance, const SeriesPoint& p, double kineticEnergy,
                        const char* phase);

// delta z between two snapshots: histogram and (r, z) map.
DisplacementResult measureDisplacement(const Snapshot& from, const Snapshot& to, const std::string& label,
                                const StudyConfig& cfg);

}  // namespace silodem::studies
