#include "silodem/render/histogram_figure.h"

#include <algorithm>
#include <cmath>

#include "chart_figure.h"

namespace silodem::render {

namespace {

// Outline of the bars as one polyline: up at the first edge, across each bin, down at the last.
// Bins with non-increasing or non-finite edges are dropped.
void steps(const HistogramSeries& s, double scale, std::vector<double>& x, std::vector<double>& y) {
  const std::size_t bins = std::min(s.counts.size(), s.binEdges.size() > 0 ? s.binEdges.size() - 1 : 0);
  bool open = false;
  double lastEdge = 0.0;
  for (std::size_t i = 0; i < bins; ++i) {
    const double lo = s.binEdges[i], hi = s.binEdges[i + 1];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) continue;
    const double c = std::isfinite(s.counts[i]) ? s.counts[i] * scale : 0.0;
    if (!open || lo != lastEdge) {  // start, or a gap after dropped bins
      if (open) {
        x.push_back(lastEdge);
        y.push_back(0.0);
      }
      x.push_back(lo);
      y.push_back(0.0);
      open = true;
    }
    x.push_back(lo);
    y.push_back(c);
    x.push_back(hi);
    y.push_back(c);
    lastEdge = hi;
  }
  if (open) {
    x.push_back(lastEdge);
    y.push_back(0.0);
  }
}

}  // namespace

void renderHistogram(const std::vector<HistogramSeries>& series, const HistogramOptions& options,
                     const std::filesystem::path& png, OffscreenContext* context) {
  PlotFrame frame = options.frame;
  if (!std::isfinite(frame.yMin) && !frame.logY) frame.yMin = 0.0;  // bars stand on zero
  // The x axis spans the bins exactly: padding would suggest empty bins that do not exist.
  double lo = INFINITY, hi = -INFINITY;
  for (const HistogramSeries& s : series)
    for (double e : s.binEdges)
      if (detail::plottable(e, frame.logX)) {
        lo = std::min(lo, e);
        hi = std::max(hi, e);
      }
  if (hi > lo) {
    if (!std::isfinite(frame.xMin)) frame.xMin = lo;
    if (!std::isfinite(frame.xMax)) frame.xMax = hi;
  }
  detail::ChartFigure figure(frame);

  std::vector<Curve> outlines;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const HistogramSeries& s = series[i];
    double total = 0.0;
    for (double c : s.counts)
      if (std::isfinite(c)) total += c;
    const double scale = options.normalise ? (total > 0.0 ? 1.0 / total : 0.0) : 1.0;
    Curve outline;
    outline.label = s.label;
    outline.colour = s.colour.value_or(paletteColour(i));
    outline.line = s.line == LineStyle::None ? LineStyle::Solid : s.line;
    outline.lineWidth = 2.5f;
    steps(s, scale, outline.x, outline.y);
    if (outline.x.empty()) continue;
    // Fill first so that every outline lies on top of every fill.
    if (options.fill) figure.addArea(outline.x, outline.y, 0.0, *outline.colour, series.size() > 1 ? 0.18 : 0.35);
    outlines.push_back(std::move(outline));
  }
  for (std::size_t i = 0; i < outlines.size(); ++i) figure.addCurve(outlines[i], i);
  figure.write(png, context);
}

}  // namespace silodem::render
