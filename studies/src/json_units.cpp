#include "silodem/studies/json_units.h"

#include <cmath>
#include <ctime>
#include <limits>

namespace silodem::studies {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double numberOrNaN(const nlohmann::json& v, const char* key) {
  if (v.is_null()) return kNaN;
  if (!v.is_number()) throw ResultFormatError(std::string("\"") + key + "\": " + v.dump() + " is not a number");
  return v.get<double>();
}

}  // namespace

nlohmann::json quantity(double value, const std::string& unit) {
  nlohmann::json v = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  return {{"value", v}, {"unit", unit}};
}

double readQuantity(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw ResultFormatError(std::string("\"") + key + "\" is missing");
  const nlohmann::json& q = j[key];
  if (q.is_object()) {
    if (!q.contains("value")) throw ResultFormatError(std::string("\"") + key + "\" has no \"value\"");
    return numberOrNaN(q["value"], key);
  }
  return numberOrNaN(q, key);
}

std::vector<double> readQuantities(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw ResultFormatError(std::string("\"") + key + "\" is missing");
  const nlohmann::json& q = j[key].is_object() ? j[key].value("values", nlohmann::json()) : j[key];
  if (!q.is_array()) throw ResultFormatError(std::string("\"") + key + "\" is not an array of numbers");
  std::vector<double> out;
  out.reserve(q.size());
  for (const nlohmann::json& v : q) out.push_back(numberOrNaN(v, key));
  return out;
}

nlohmann::json numberRows(const std::vector<std::vector<double>>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& row : rows) {
    nlohmann::json r = nlohmann::json::array();
    for (double x : row) r.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::vector<double>> readNumberRows(const nlohmann::json& j) {
  if (!j.is_array()) throw ResultFormatError("rows: not an array");
  std::vector<std::vector<double>> out;
  for (const nlohmann::json& row : j) {
    if (!row.is_array()) throw ResultFormatError("rows: a row is not an array");
    std::vector<double>& r = out.emplace_back();
    for (const nlohmann::json& v : row) r.push_back(numberOrNaN(v, "rows"));
  }
  return out;
}

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

}  // namespace silodem::studies
