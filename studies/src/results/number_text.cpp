#include "silodem/studies/results/number_text.h"

#include <cmath>
#include <cstdio>

namespace silodem::studies {

std::string formatNumber(double v, int significant) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", significant, v);
  return b;
}

}  // namespace silodem::studies
