#include "silodem/studies/json_units.h"

#include <cmath>
#include <ctime>

namespace silodem::studies {

nlohmann::json quantity(double value, const std::string& unit) {
  nlohmann::json v = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  return {{"value", v}, {"unit", unit}};
}

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

}  // namespace silodem::studies
