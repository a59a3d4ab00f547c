#pragma once
// What the `tradeoff` study measures in each run (tradeoff.h): the headline quantities, their
// units and how their errors are taken. One table for the runner, the analysis, result.json's
// "quantities" list and render.
#include <string>
#include <vector>

namespace silodem::studies {

// `perR`: divided by R before comparing across system sizes (they scale with R at a fixed
// aspect: sigma_sat = rho g l and l = R / (2 mu_w kappa)). `raw`: the value is its own error
// (the reference has none to speak of). `model`: a property of the contact model and dt alone,
// measured apart from the run, so without chaos: it has no noise floor.
struct TradeoffQuantityDef {
  const char* key;
  const char* unit;
  const char* label;
  bool perR;
  bool raw;
  bool model;
};

// The headline quantities, in the order results and figures list them.
const std::vector<TradeoffQuantityDef>& tradeoffQuantities();

// The unit of any value in a run's "results": a headline quantity's, or of the extras a run
// also reports (initial_saturation_stress, final_apparent_mass); "1" for anything else.
std::string tradeoffResultUnit(const std::string& key);

// How errors are taken, as result.json's "quantities" state it.
inline constexpr const char* kErrorIsValue = "the value itself";
inline constexpr const char* kErrorIsRelative = "|x - x_ref| / |x_ref|, x the mean over replicas";

}  // namespace silodem::studies
