#pragma once
// The resource bounds validate() enforces beyond the physical ranges: how many steps a phase
// may take, how many grains a scene may hold, how large its grids may grow. A config past one
// would run for months, exhaust memory, or overflow a step count (a move of 1e15 d once ran as
// one step and reported "complete"). They are estimated from the config before anything is
// allocated; each refusal names the field, the estimate and the bound.
//
// The bounds are compile-time constants: a study that truly needs more changes them here.
#include <cstdint>

#include "silodem/studies/study_config.h"

namespace silodem::studies {

// Steps of one phase (a pour, a settling, a wall movement, a relaxation): 1e9 steps is about
// four days for 3,000 grains on one core; a step count this size still fits int64_t exactly.
inline constexpr double kMaxPhaseSteps = 1e9;
// Grains of a scene, mobile and base together (about 2 GB of particle state and lists).
inline constexpr double kMaxParticles = 1e7;
// The container's volume, (2R)^2 times the height grains reach, in d^3: bounds the cell grid.
inline constexpr double kMaxVolume = 1e8;
// Bins along one axis of a profile, histogram or map, and cells of one (r, z) map.
inline constexpr double kMaxBins = 1e5;
inline constexpr double kMaxMapCells = 1e6;
// Time-series samples of one run, and snapshots asked for per run.
inline constexpr double kMaxSeriesSamples = 1e6;
inline constexpr int kMaxSnapshots = 1000;

// Throws ConfigError (config_io.h) for the first bound the config would pass. Run after the
// range checks, so every number here is finite and positive where it must be.
void validateResources(const StudyConfig& config);

}  // namespace silodem::studies
