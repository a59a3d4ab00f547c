#include "silodem/studies/json_units.h"

#include <cmath>

namespace silodem::studies {

nlohmann::json quantity(double value, const std::string& unit) {
  nlohmann::json v = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  return {{"value", v}, {"unit", unit}};
}

}  // namespace silodem::studies
