// Dash patterns cut by hand, in plot pixels, and drawn with a solid pen: VTK's own patterns are
// fixed at a few window pixels, so a dotted line comes out as faint hatching.
#include "chart_dashes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace silodem::render::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Pattern of on/off lengths, in multiples of the line width; starts "on".
std::vector<double> dashPattern(LineStyle style) {
  switch (style) {
    case LineStyle::Dashed: return {4.0, 2.5};
    case LineStyle::Dotted: return {1.0, 1.6};
    case LineStyle::DashDot: return {4.0, 1.8, 1.0, 1.8};
    default: return {};
  }
}

}  // namespace

void dashCurve(const std::vector<double>& x, const std::vector<double>& y, LineStyle style,
               double lineWidth, const std::array<double, 4>& range, bool logX, bool logY,
               double pixelsX, double pixelsY, std::vector<double>& outX, std::vector<double>& outY) {
  outX.clear();
  outY.clear();
  const std::vector<double> pattern = dashPattern(style);
  const std::size_t n = std::min(x.size(), y.size());
  if (pattern.empty() || n < 2) {
    outX.assign(x.begin(), x.begin() + n);
    outY.assign(y.begin(), y.begin() + n);
    return;
  }
  auto tx = [&](double v) { return logX ? std::log10(v) : v; };
  auto ty = [&](double v) { return logY ? std::log10(v) : v; };
  auto ux = [&](double v) { return logX ? std::pow(10.0, v) : v; };
  auto uy = [&](double v) { return logY ? std::pow(10.0, v) : v; };
  const double sx = pixelsX / std::max(tx(range[1]) - tx(range[0]), 1e-300);
  const double sy = pixelsY / std::max(ty(range[3]) - ty(range[2]), 1e-300);

  std::size_t phase = 0;                         // index into the pattern
  double left = pattern[0] * lineWidth;          // pixels left in this phase
  auto on = [&] { return phase % 2 == 0; };
  outX.push_back(x[0]);
  outY.push_back(y[0]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double ax = tx(x[i]), ay = ty(y[i]), bx = tx(x[i + 1]), by = ty(y[i + 1]);
    const double len = std::hypot((bx - ax) * sx, (by - ay) * sy);
    double done = 0.0;  // pixels of this segment consumed
    while (len - done > left) {
      done += left;
      const double t = done / len;
      const double px = ux(ax + t * (bx - ax)), py = uy(ay + t * (by - ay));
      if (on()) {  // end of a dash
        outX.push_back(px);
        outY.push_back(py);
        outX.push_back(kNaN);
        outY.push_back(kNaN);
      } else {  // start of the next dash
        outX.push_back(px);
        outY.push_back(py);
      }
      phase = (phase + 1) % pattern.size();
      left = pattern[phase] * lineWidth;
    }
    left -= len - done;
    if (on()) {
      outX.push_back(x[i + 1]);
      outY.push_back(y[i + 1]);
    }
  }
  // Drop dashes of a single point (VTK complains about lines of fewer than two points).
  std::vector<double> keptX, keptY;
  for (std::size_t i = 0; i < outX.size(); ++i) {
    const bool gap = std::isnan(outX[i]);
    const bool prevGap = i == 0 || std::isnan(outX[i - 1]);
    const bool nextGap = i + 1 == outX.size() || std::isnan(outX[i + 1]);
    if (!gap && prevGap && nextGap) continue;
    if (gap && (keptX.empty() || std::isnan(keptX.back()))) continue;
    keptX.push_back(outX[i]);
    keptY.push_back(outY[i]);
  }
  outX.swap(keptX);
  outY.swap(keptY);
}

}  // namespace silodem::render::detail
