#pragma once
// The `tradeoff` study: what accuracy each numerical or physical setting buys, and at what cost.
// One small scene (a poured packing, a short upward wall movement, relaxation) is run over a
// grid of settings, one setting varied at a time from a base; each run reports its cost (wall
// seconds, particle-steps per second) and its headline results, and the error of those relative
// to the most accurate setting of that sweep. Replicas of the base run measure the noise floor
// below which an error means nothing: the same packing nudged by 1e-9 d (the chaos of the grain
// dynamics; the largest of a few nudges), and a second pour with another seed (the spread
// between packings). The restitution's error is that of the worst of 16 impact phases.
//
// How each sweep is made:
//   dt         from the base packing; reference: the smallest dt
//   k_n        base packing re-settled under the softer model, with dt ~ sqrt(m/k_n), k_t = (2/7)
//              k_n and gamma_n ~ sqrt(k_n) (which keeps the restitution); reference: the stiffest
//   skin       from the base packing; reference: the base skin (results should not change at all)
//   settle     one pour settled on to each threshold in turn (used for the relaxation too);
//              reference: the smallest threshold
//   size       one pour per N, R = R_0 (N/N_0)^(1/3) (fixed aspect); reference: the largest N;
//              saturation stress, l and the maximum overlap are compared divided by R
//   speed      from the base packing, all to the same wall distance; reference: the slowest
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/run_control.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

struct TradeoffOptions {
  std::string outDir;  // tradeoff.json (rewritten atomically after every run) and runs/snapshots/
  // The base scene. Model, pour, measurement settings and threads come from the StudyConfig.
  int n = 800;                   // mobile grains
  double radius = 4;             // R, d
  double wallSpeed = 0.1;        // d/tau, upward
  double moveDistance = 0.5;     // d (the saturation stress is near its minimum by 0.3 d)
  double settleThreshold = 1e-7; // mgd per grain, packing and relaxation
  double relaxMaxTime = 20;      // tau
  // The grids (the base value of each is added where missing). Empty: sweep skipped.
  std::vector<double> dts{2e-5, 5e-5, 1e-4, 2e-4, 4.5e-4, 1e-3};
  std::vector<double> kns{2e5, 2e4, 2e3};
  std::vector<double> skins{0.1, 0.3, 0.6};
  std::vector<double> settleThresholds{1e-5, 1e-6, 1e-7, 1e-8};
  std::vector<int> sizes{500, 800, 1500};
  std::vector<double> speeds{1, 0.3, 0.1, 0.03};
  int perturbedReplicas = 3;     // the base run from the base packing nudged by 1e-9 d, with as
                                 // many different nudges (one sample of chaos is not a spread)
  bool seedReplica = true;       // the base run from a pour with packing.seed + 1
  std::vector<double> tolerances{0.05, 0.01};  // relative errors the recommendations are made for
};

// Runs the grid and returns the result (also written as outDir/tradeoff.json):
// {"study": "tradeoff", "complete", "machine": {...}, "base": {...}, "quantities": [...],
//  "runs": [{"sweep", "value", "unit", "reference", "status", "wall_seconds",
//            "particle_steps", "particle_steps_per_second", "packing_seconds", "results": {...},
//            "errors": {...}}, ...],
//  "noise_floor": {...}, "pareto": {...}, "recommendations": ["for kappa within 5 %: ...", ...]}
// A run that fails numerically is recorded with its status and the grid goes on. Throws
// StopRequested between runs when control.stopRequested() says so (tradeoff.json then holds the
// runs done so far, "complete": false).
nlohmann::json runTradeoff(const StudyConfig& base, const TradeoffOptions& options, const RunControl& control);

// The recommendation lines for a tradeoff result (its "runs" and "noise_floor"), in the form
// "for kappa within 5 %: dt at most 2e-4 tau, k_n at least 2e4 mg/d, ...". Exposed so that a
// stored result can be re-summarised with other tolerances.
std::vector<std::string> tradeoffRecommendations(const nlohmann::json& result, const std::vector<double>& tolerances);

}  // namespace silodem::studies
