#pragma once
// How config values and limits are written in ConfigError messages: shared by the range
// checks (config_io.cpp) and the resource bounds (config_bounds.cpp).
#include <cmath>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/number_text.h"
#include "silodem/studies/strict_json.h"

namespace silodem::studies::detail {

// A checked number: JSON text as the user would have typed it ("1", not dump()'s "1.0").
// JSON has no NaN or infinity (dump() would print null), but a config built in code can.
inline std::string valueText(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return jsonText(v);
}

inline std::string num(double v) { return formatNumber(v, 6); }

// A computed limit, shown to 3 significant digits and rounded inwards (down for an upper
// limit, up for a lower one), so that the number printed in the message is itself accepted
// when copied into the config.
inline std::string limitRounded(double v, bool up) {
  if (!(v > 0) || !std::isfinite(v)) return num(v);
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 2);
  std::ostringstream s;
  s.precision(3);
  s << (up ? std::ceil(v / scale) : std::floor(v / scale)) * scale;
  return s.str();
}
inline std::string limitDown(double v) { return limitRounded(v, false); }
inline std::string limitUp(double v) { return limitRounded(v, true); }

}  // namespace silodem::studies::detail
