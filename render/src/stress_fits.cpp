#include "silodem/render/stress_fits.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace silodem::render {

double janssenStress(double depth, double rho, double l, double g) {
  if (!std::isfinite(depth) || !std::isfinite(rho) || !std::isfinite(l) || !(l > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  if (depth <= 0.0) return 0.0;
  return rho * g * l * -std::expm1(-depth / l);
}

double reversedJanssenStress(double depth, double rho, double l, double g) {
  if (!std::isfinite(depth) || !std::isfinite(rho) || !std::isfinite(l) || !(l > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  if (depth <= 0.0) return 0.0;
  return rho * g * l * std::expm1(depth / l);
}

double vanelClementStress(double depth, double rho, double l, double a, double g) {
  if (!std::isfinite(a)) return std::numeric_limits<double>::quiet_NaN();
  a = std::max(a, 0.0);
  if (!std::isfinite(depth) || !std::isfinite(rho)) return std::numeric_limits<double>::quiet_NaN();
  if (depth <= 0.0) return 0.0;
  if (depth < a) return rho * g * depth;
  const double tail = janssenStress(depth - a, rho, l, g);
  return std::isfinite(tail) ? rho * g * a + tail : tail;
}

}  // namespace silodem::render
