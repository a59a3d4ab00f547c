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
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/config_io.h"
#include "silodem/studies/study.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

// Runs the grid of cfg.tradeoff and returns the result, also written to
// options.outDir/result.json (atomically, after every run, "complete": false until the end):
// {"schema_version", "study": "tradeoff", "preset", "config", "complete", "provenance",
//  "machine", "base", "quantities": [...], "packings": [...],
//  "runs": [{"sweep", "value", "unit", "tag", "reference", "status", "wall_seconds",
//            "particle_steps_per_second", "results", "results_sem", "errors",
//            "error_uncertainty", "replicas": [...], ...}, ...],
//  "noise_floor": {...}, "pareto": {...}, "recommendations": ["for kappa ... within 5 %: ...", ...]}
// Packings come from (and go to) options.packingCache. `previous`: the result.json of an
// interrupted session of the same config; its finished replica runs are taken as they are.
// A run that fails numerically is recorded with its status and the grid goes on. Throws
// StopRequested (after writing result.json) when options.control.stopRequested says so.
nlohmann::json runTradeoff(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options,
                           const nlohmann::json* previous = nullptr);

// Continues the interrupted tradeoff in outDir (its result.json, "complete": false). Throws
// StateFileError when there is none to continue, ConfigError when this build refuses its config.
// `config`, if given, receives the config it continues.
nlohmann::json resumeTradeoff(const std::string& outDir, const StudyOptions& options,
                              ResolvedConfig* config = nullptr);

// The recommendation lines for a tradeoff result (its "runs"), in the form
// "for kappa after relaxation within 5 %: dt at most 2e-4 tau (dt = 4.5e-4 tau is off by ...),
// k_n at least 2e4 mg/d, ...". Exposed so that a stored result can be re-summarised with other
// tolerances.
std::vector<std::string> tradeoffRecommendations(const nlohmann::json& result, const std::vector<double>& tolerances);

}  // namespace silodem::studies
