#pragma once
// One wall movement: from the packing, move the side wall at v_s for t_s or Delta z, taking
// snapshots on the way, stop, relax to quiescence, take the final snapshot.
#include <cstdint>
#include <string>
#include <vector>

#include "silodem/engine/simulation.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/results/wall_run_result.h"
#include "silodem/studies/run_control.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

struct WallRunOutcome {
  WallRunResult run;   // the `runs[]` entry of SCHEMA.md
  RunSummary summary;  // the `summary.runs[]` entry
  int64_t particleSteps = 0;
};

// `runDir` is the result folder; snapshot CSVs go to runDir/snapshots/<tag>_<label>.csv.
// With `checkpoints`, writes checkpoints of phase "move" and "relax" as they fall due (their
// phase JSON carries "run": `tag`; throws StopRequested after one when a stop was requested);
// with `resume`, continues from such a checkpoint of this run. Throws NumericalFailure.
WallRunOutcome runWall(const StudyConfig& cfg, const EngineState& packing, double speed,
                      const std::string& runDir, const std::string& tag, const RunControl& control,
                      Checkpointer* checkpoints = nullptr, const PhaseResume* resume = nullptr);

std::string speedLabel(double speed);

// Integer step counts for every event of a run, so the schedule has no round-off drift. The
// LAMMPS export (lammps_deck.h) writes the same steps.
struct Schedule {
  int64_t moveSteps = 0, seriesSteps = 0;
  std::vector<int64_t> snapSteps;  // the moving snapshots, sorted
  // Distances this run's wall does not reach (a slow wall for t_s) are listed in its result:
  // validate() refuses only those no run of the sweep reaches.
  std::vector<double> beyondMove;
};
// Throws StudyError for a movement whose step count does not fit.
Schedule scheduleFor(const StudyConfig& cfg, double speed);

// How many series intervals a relaxation that never reaches its threshold runs before
// relax_max_time has passed, as WallRun decides it: on the engine's clock, summed step by step
// (t += dt) from `startTime` through the movement, not on the exact product of the counts.
int64_t relaxIntervalsAtMost(const StudyConfig& cfg, const Schedule& plan, double startTime = 0);

// The runs[] entry of a finished run from its snapshots (start, the moving ones, stop, relaxed,
// in that order) and its series: runWall and the LAMMPS import (lammps_import.h) alike.
WallRunResult assembleWallRun(const StudyConfig& cfg, double speed, const std::string& tag, int64_t moveSteps,
                              double relaxTime, bool settled, const std::vector<Snapshot>& snaps,
                              const std::vector<double>& beyondMove, SeriesResult series);

// "" for replica 0 (its files keep the single-replica names), else "replica<k>-".
std::string replicaPrefix(int k);

}  // namespace silodem::studies
