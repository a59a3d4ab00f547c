#pragma once
// Making the initial packing by pouring (method P1, docs/physics.md): grains inserted at random
// non-overlapping positions in a region that rises with the pile, at a steady rate, onto a
// rough base; then settling to quiescence.
#include <cstdint>

#include "silodem/engine/simulation.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/run_control.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

struct PourResult {
  EngineState state;         // quiescent packing, time reset to 0
  int baseGrains = 0;
  double pourTime = 0;       // tau until the last grain was inserted
  double settleTime = 0;     // tau after that until quiescence
  double kineticEnergy = 0;  // per grain at the end, mgd
  int64_t particleSteps = 0;
  double wallSeconds = 0;    // over all sessions, when resumed
};

// The rough base a pour of `cfg` starts from (its seed, radius and base height), alone: the
// first grains of pourPacking's state, and what a LAMMPS pour (lammps_pour.h) pours onto.
EngineState pourBase(const StudyConfig& cfg);

// Throws StudyError if the packing does not settle within packing.settle_max_time and
// NumericalFailure if the run goes numerically wrong. With `checkpoints`, writes checkpoints
// of phase "pour" and "settle" as they fall due (and throws StopRequested after one when a stop
// was requested); with `resume`, continues from such a checkpoint instead of starting afresh.
PourResult pourPacking(const StudyConfig& cfg, const RunControl& control, Checkpointer* checkpoints = nullptr,
                       const PhaseResume* resume = nullptr);

}  // namespace silodem::studies
