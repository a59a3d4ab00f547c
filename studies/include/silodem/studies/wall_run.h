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

}  // namespace silodem::studies
