#pragma once
// The settings the `tradeoff` study varies (tradeoff.h), one sweep each: how a value is named
// and which direction is the more accurate.
#include <string>
#include <vector>

namespace silodem::studies {

struct TradeoffSweepDef {
  const char* name;      // a run's "sweep"
  const char* unit;      // of its value
  const char* phrase;    // in recommendations
  bool accurateIsSmall;  // dt, skin, settle threshold, wall speed: smaller is more accurate
};

// In the order recommendations name them.
const std::vector<TradeoffSweepDef>& tradeoffSweeps();
// nullptr for a name that is no sweep ("base", "replica").
const TradeoffSweepDef* tradeoffSweep(const std::string& name);

}  // namespace silodem::studies
