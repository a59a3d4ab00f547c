#pragma once
// The `tradeoff` study: what accuracy each numerical or physical setting buys, and at what cost.
// One small scene (a poured packing, a short upward wall movement, relaxation) is run over a
// grid of settings (TradeoffConfig), one setting varied at a time from a base; each run reports
// its cost (wall seconds, particle-steps per second) and its headline results, and the error of
// those relative to the most accurate setting of that sweep.
//
// Noise: the grain dynamics are chaotic, so one run of a setting is one sample. Each setting is
// run `replicas` times from its packing nudged by 1e-9 d (a different nudge each time, the
// first none); results are the replica means, and each error carries a one-sigma uncertainty
// from the standard errors. With replicas = 1 the uncertainty is the noise of a single run,
// measured from `noise_replicas` nudged runs of the base (and a second seed for the size
// sweep). A recommendation counts a setting as within a tolerance only when its error plus
// twice its uncertainty is, and says so where the replicas cannot tell.
//
// How each sweep is made:
//   dt         from the base packing; reference: the smallest dt
//   k_n        base packing re-settled under the softer model, with dt ~ sqrt(m/k_n), k_t = (2/7)
//              k_n and gamma_n ~ sqrt(k_n) (which keeps the restitution); reference: the stiffest
//   skin       from the base packing; reference: the base skin (results should not change at all)
//   settle     one pour settled on to each threshold in turn (used for the relaxation too);
//              reference: the smallest threshold. The base packing is that pour at the base
//              threshold, so it depends on this sweep's loosest value (without the sweep the
//              pour goes straight to the base threshold: another packing)
//   size       one pour per N, R = R_0 (N/N_0)^(1/3) (fixed aspect); reference: the largest N;
//              saturation stress, l and the maximum overlap are compared divided by R
//   speed      from the base packing, all to the same wall distance; reference: the slowest
// Restitution (the worst of 16 impact phases) and energy drift are properties of the model and
// dt, measured apart from the runs and without noise.
//
// Where the parts are: tradeoff.cpp (the grid), tradeoff_runner.cpp (running a setting),
// tradeoff_probes.cpp (restitution, energy drift), tradeoff_analysis.h (statistics, errors,
// noise floor, Pareto fronts), tradeoff_recommendations.h (the advice in words), and
// results/tradeoff_result.h (the result's structs and JSON).
#include <nlohmann/json.hpp>

#include "silodem/studies/checkpoint.h"
#include "silodem/studies/results/tradeoff_result.h"
#include "silodem/studies/study.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

// Runs the grid of cfg.tradeoff (its resolved JSON: cfgJson) and returns the result, also
// written to options.outDir/result.json (atomically, after every setting, "complete": false
// until the end). Packings come from (and go to) options.packingCache.
//
// Resumable as the sweep studies are (study.h): options.outDir/checkpoint.state holds the
// finished replica runs, written after each of them (and by the pours and wall runs, when
// checkpoint_interval falls due within them or a stop is asked); resumeStudy() continues from
// it, running again the pour or run that was interrupted, to the same numbers. The checkpoint
// goes when the grid is complete. options.checkpoints is not consulted: a grid without its
// checkpoint could not be resumed.
//
// A run that fails numerically is recorded with its status and the grid goes on. Throws
// StopRequested (after writing the checkpoint and result.json) when
// options.control.stopRequested says so, StudyError when the base packing cannot be made.
TradeoffResult runTradeoff(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options);

// Continues the interrupted tradeoff of `checkpoint` (loaded from checkpointPath(outDir)),
// whose config, read by this build, is cfg and cfgJson (checkpointConfig()). Throws as
// runTradeoff, and StateFileError when the checkpoint holds no tradeoff progress.
TradeoffResult resumeTradeoff(const StudyConfig& cfg, const nlohmann::json& cfgJson, const CheckpointData& checkpoint,
                              const StudyOptions& options);

}  // namespace silodem::studies
