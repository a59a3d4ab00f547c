#include "silodem/studies/tradeoff_sweeps.h"

namespace silodem::studies {

const std::vector<TradeoffSweepDef>& tradeoffSweeps() {
  static const std::vector<TradeoffSweepDef> s{
      {"dt", "tau", "dt", true},
      {"kn", "mg/d", "k_n", false},
      {"skin", "d", "skin", true},
      {"settle_threshold", "mgd", "settle threshold", true},
      {"size", "1", "N", false},
      {"wall_speed", "d/tau", "v_s", true},
  };
  return s;
}

const TradeoffSweepDef* tradeoffSweep(const std::string& name) {
  for (const TradeoffSweepDef& s : tradeoffSweeps())
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace silodem::studies
