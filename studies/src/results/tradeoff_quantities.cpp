#include "silodem/studies/results/tradeoff_quantities.h"

namespace silodem::studies {

const std::vector<TradeoffQuantityDef>& tradeoffQuantities() {
  static const std::vector<TradeoffQuantityDef> q{
      {"saturation_stress", "mg/d^2", "saturation stress after relaxation", true, false, false},
      {"min_saturation_stress", "mg/d^2", "minimum saturation stress while moving", true, false, false},
      {"janssen_l", "d", "Janssen l after relaxation", true, false, false},
      {"kappa", "1", "kappa after relaxation", false, false, false},
      {"height_change_percent", "%", "height change", false, false, false},
      {"max_overlap", "d", "maximum overlap", true, false, false},
      {"restitution", "1", "restitution (worst impact phase)", false, false, true},
      {"energy_drift", "1", "energy drift", false, true, true},
  };
  return q;
}

std::string tradeoffResultUnit(const std::string& key) {
  for (const TradeoffQuantityDef& q : tradeoffQuantities())
    if (key == q.key) return q.unit;
  if (key == "initial_saturation_stress") return "mg/d^2";
  return "1";
}

}  // namespace silodem::studies
