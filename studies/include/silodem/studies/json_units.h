#pragma once
// Every number in the results carries its unit (SCHEMA.md): scalars as {value, unit}, arrays
// as {values, unit}. NaN and infinities become null, which JSON can hold.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace silodem::studies {

nlohmann::json quantity(double value, const std::string& unit);
template <class T>
nlohmann::json quantities(const std::vector<T>& values, const std::string& unit) {
  return {{"values", values}, {"unit", unit}};
}

// The time now, UTC, ISO 8601 to the second: how results stamp their start and end.
std::string isoNow();

}  // namespace silodem::studies
