// Small text and layout helpers of the study figures.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"
#include "silodem/studies/results/number_text.h"

namespace silodem::render::detail {

std::string meanText(double mean, double sem) {
  return std::isfinite(mean) ? studies::formatWithError(mean, sem, " \u00b1 ") : "n/a";
}

std::string signedFmt(double v) { return (std::isfinite(v) && v > 0 ? "+" : "") + fmt(v); }

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_')
      out += c;
    else if (c == '+')
      out += 'p';
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && (out.back() == '_' || out.back() == '.')) out.pop_back();
  return out.empty() ? "x" : out;
}

std::string snapshotWhen(const Snapshot& s) {
  std::string out;
  if (std::isfinite(s.time)) out += "t = " + fmt(s.time) + " " + kTau;
  if (std::isfinite(s.wallDistance))
    out += (out.empty() ? "" : ", ") + std::string("wall ") + signedFmt(s.wallDistance) + " d";
  return out;
}

std::string describeSelection(const DisplacementResult& d) {
  std::string out;
  if (std::isfinite(d.zInitialMin)) out += "z_initial_min = " + fmt(d.zInitialMin) + " d, ";
  if (std::isfinite(d.zInitialMax)) out += "z_initial_max = " + fmt(d.zInitialMax) + " d, ";
  return out + "particles = " + std::to_string(d.particles);
}

std::string snapshotPanelLabel(const Snapshot& s) {
  const std::string out = s.label.empty() ? "snapshot" : s.label;
  const std::string when = snapshotWhen(s);
  return when.empty() ? out : out + "\n" + when;
}

std::vector<std::size_t> pickEvenly(std::size_t n, std::size_t k) {
  std::vector<std::size_t> out;
  if (n == 0 || k == 0) return out;
  if (n <= k) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t idx = k == 1 ? 0 : static_cast<std::size_t>(std::lround(double(i) * (n - 1) / double(k - 1)));
    if (out.empty() || out.back() != idx) out.push_back(idx);
  }
  return out;
}

Rgb orderedColour(std::size_t i, std::size_t n) {
  if (n <= 7) return paletteColour(i);
  static constexpr double kStops[][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {200, 200, 40}};
  const double t = n > 1 ? double(i) / double(n - 1) * 4.0 : 0.0;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  auto mix = [&](int c) { return static_cast<unsigned char>(kStops[k][c] + f * (kStops[k + 1][c] - kStops[k][c])); };
  return Rgb{mix(0), mix(1), mix(2)};
}

std::vector<double> asDoubles(const std::vector<int64_t>& counts) { return {counts.begin(), counts.end()}; }

bool anyFinitePoint(const std::vector<Curve>& curves) {
  for (const Curve& c : curves)
    for (std::size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i)
      if (std::isfinite(c.x[i]) && std::isfinite(c.y[i])) return true;
  return false;
}

}  // namespace silodem::render::detail
