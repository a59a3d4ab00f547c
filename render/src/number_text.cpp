#include "number_text.h"

#include "silodem/studies/results/number_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace silodem::render::detail {

std::string fmt(double v, int significant) {
  return std::isfinite(v) ? studies::formatNumber(v, significant) : "n/a";
}

std::vector<std::string> tickLabels(const std::vector<double>& ticks, double step) {
  double largest = 0.0;
  for (double v : ticks)
    if (std::isfinite(v)) largest = std::max(largest, std::abs(v));
  step = std::abs(step);
  if (!(step > 0.0) || !std::isfinite(step)) step = largest > 0.0 ? largest : 1.0;  // a lone tick
  // Long runs of zeros ("0.00005", "250000") are harder to read than an exponent.
  const bool fixedPoint = largest < 1e5 && step >= 1e-4;
  // A thousandth of the step apart from its tick, a label is nearer its own tick than any
  // other: labels that all pass are distinct.
  const double tolerance = 1e-3 * step;

  std::vector<std::string> out(ticks.size());
  for (int digits = fixedPoint ? 0 : 1; digits <= 17; ++digits) {
    bool readsBack = true;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      double v = ticks[i];
      if (!std::isfinite(v)) {
        out[i] = "n/a";
        continue;
      }
      if (std::abs(v) < 1e-9 * step) v = 0.0;
      char buf[64];
      std::snprintf(buf, sizeof buf, fixedPoint ? "%.*f" : "%.*g", digits, v);
      const double back = std::strtod(buf, nullptr);
      out[i] = buf + (back == 0.0 && buf[0] == '-' ? 1 : 0);  // "-0" only from rounding
      readsBack = readsBack && std::abs(back - v) <= tolerance;
    }
    if (readsBack) break;
  }
  return out;
}

}  // namespace silodem::render::detail
