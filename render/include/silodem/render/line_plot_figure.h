#pragma once
// Line plots: several curves y(x), solid or dashed / dotted (fits), optional markers, log axes.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "silodem/render/colour.h"
#include "silodem/render/plot_frame.h"

namespace silodem::render {

class OffscreenContext;

enum class LineStyle { Solid, Dashed, Dotted, DashDot, None };
enum class Marker { None, Circle, Square, Diamond, Cross, Plus };

struct Curve {
  std::string label;        // shown in the legend; empty keeps it out of the legend
  std::vector<double> x, y; // equal length; pairs with a non-finite value are skipped
  std::optional<Rgb> colour;  // default: the palette colour of the curve's index
  LineStyle line = LineStyle::Solid;
  Marker marker = Marker::None;
  float lineWidth = 3.0f;   // pixels at 1200 x 900, scaled with the figure
  // A key for a style (e.g. "Janssen fit" dotted, grey): shown in the legend only; x, y unused.
  bool legendOnly = false;
  // Uncertainty of each y (e.g. the standard error over replicas), same length as y; empty for
  // none, NaN or 0 where a point has none. Drawn as error bars, or as a translucent band
  // y +- yErr behind the curve when `errorBand`. The axes always include it.
  std::vector<double> yErr = {};
  bool errorBand = false;
};

// Writes the chart to `png` (PNG, frame.width x frame.height). Curves without a single finite
// point are skipped; with none left the frame is drawn with a "no data" note.
// Throws RenderError if the picture cannot be made.
void renderLinePlot(const std::vector<Curve>& curves, const PlotFrame& frame,
                    const std::filesystem::path& png, OffscreenContext* context = nullptr);

}  // namespace silodem::render
