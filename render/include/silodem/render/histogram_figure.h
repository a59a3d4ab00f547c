#pragma once
// Histograms (e.g. counts of delta z / d, or zeta per contact region) drawn as outlined steps,
// one or more series overlaid, each lightly filled.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "silodem/render/colour.h"
#include "silodem/render/line_plot_figure.h"
#include "silodem/render/plot_frame.h"

namespace silodem::render {

class OffscreenContext;

struct HistogramSeries {
  std::string label;
  std::vector<double> binEdges;  // counts.size() + 1 increasing edges
  std::vector<double> counts;    // non-finite counts are drawn as 0
  std::optional<Rgb> colour;     // default: palette colour of the series' index
  LineStyle line = LineStyle::Solid;
};

struct HistogramOptions {
  PlotFrame frame;
  // Divide each series by its total, so that regions of very different size compare
  // (the y label should then say "fraction").
  bool normalise = false;
  bool fill = true;  // translucent fill under each outline
};

// Writes the histogram to `png`. Series with no usable bin are skipped (a "no data" note
// remains if none is left). Throws RenderError if the picture cannot be made.
void renderHistogram(const std::vector<HistogramSeries>& series, const HistogramOptions& options,
                     const std::filesystem::path& png, OffscreenContext* context = nullptr);

}  // namespace silodem::render
