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

std::string formatWithError(double value, double error, const std::string& plusMinus, int significant) {
  if (!std::isfinite(value) || !(std::isfinite(error) && error > 0))
    return formatNumber(value, significant) + (std::isfinite(error) && error == 0 && std::isfinite(value) ? plusMinus + "0" : "");
  // The decimal place of the error's second significant digit.
  const int place = static_cast<int>(std::floor(std::log10(error))) - 1;
  char b[96], e[48];
  if (place >= 0) {
    const double unit = std::pow(10.0, place);
    std::snprintf(b, sizeof b, "%.0f", std::round(value / unit) * unit);
    std::snprintf(e, sizeof e, "%.0f", std::round(error / unit) * unit);
  } else {
    std::snprintf(b, sizeof b, "%.*f", -place, value);
    std::snprintf(e, sizeof e, "%.*f", -place, error);
  }
  // Very small or large numbers read better in exponent form.
  if (std::fabs(value) >= 1e6 || (value != 0 && std::fabs(value) < 1e-4)) {
    std::snprintf(b, sizeof b, "%.2g", value);
    std::snprintf(e, sizeof e, "%.2g", error);
  }
  return std::string(b) + plusMinus + e;
}

std::string formatRate(double v) {
  if (!std::isfinite(v) || std::fabs(v) < 1e4) return formatNumber(v, 3);
  int exponent = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  double mantissa = v / std::pow(10.0, exponent);
  // 9.996e6 rounds to 10.0: carry into the exponent.
  if (std::fabs(std::round(mantissa * 100.0) / 100.0) >= 10.0) {
    mantissa /= 10.0;
    ++exponent;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3ge%d", mantissa, exponent);
  return buf;
}

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "n/a";
  const long long s = std::llround(seconds);
  char b[48];
  if (s < 60) std::snprintf(b, sizeof b, "%lld s", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%lld min %lld s", s / 60, s % 60);
  else std::snprintf(b, sizeof b, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  return b;
}

}  // namespace silodem::studies
