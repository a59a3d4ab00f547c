#pragma once
// Every number in the results carries its unit (SCHEMA.md): scalars as {value, unit}, arrays
// as {values, unit}. NaN and infinities become null, which JSON can hold; reading gives null
// back as NaN. This is the one place where results turn into JSON and back.
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace silodem::studies {

// A result file whose shape is not the one this build reads: names the piece and the defect.
class ResultFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json quantity(double value, const std::string& unit);
template <class T>
nlohmann::json quantities(const std::vector<T>& values, const std::string& unit) {
  nlohmann::json a = nlohmann::json::array();
  for (const T& v : values) {
    if constexpr (std::is_floating_point_v<T>)
      a.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    else
      a.push_back(v);
  }
  return {{"values", std::move(a)}, {"unit", unit}};
}

// j[key] as {"value": x | null} (or a bare number): x, or NaN for null. Throws
// ResultFormatError naming `key` when it is missing or not a number.
double readQuantity(const nlohmann::json& j, const char* key);
// j[key] as {"values": [...]} (or a bare array); null entries become NaN.
std::vector<double> readQuantities(const nlohmann::json& j, const char* key);
// A plain member, through nlohmann's conversions, with ResultFormatError naming `key`.
template <class T>
T readMember(const nlohmann::json& j, const char* key) {
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw ResultFormatError(std::string("\"") + key + "\": " + e.what());
  }
}
// Rows of numbers with null for NaN ([[1, null], ...]) and back.
nlohmann::json numberRows(const std::vector<std::vector<double>>& rows);
std::vector<std::vector<double>> readNumberRows(const nlohmann::json& j);

// Runs `read`, prefixing any ResultFormatError or JSON error with `where` ("runs[2].series").
template <class F>
auto readingPart(const std::string& where, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const ResultFormatError& e) {
    throw ResultFormatError(where + "." + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw ResultFormatError(where + ": " + e.what());
  }
}

// The time now, UTC, ISO 8601 to the second: how results stamp their start and end.
std::string isoNow();

}  // namespace silodem::studies
