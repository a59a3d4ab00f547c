#pragma once
// What every 2D chart shares: title, axis labels (with units), size, axis scales and ranges.

#include <limits>
#include <string>

namespace silodem::render {

// Auto puts the legend in the corner where it covers the fewest data points.
enum class LegendCorner { Auto, TopRight, TopLeft, BottomRight, BottomLeft };

struct PlotFrame {
  std::string title;
  std::string xLabel;  // with the unit, e.g. "depth z0 - z (d)"
  std::string yLabel;
  int width = 1200;
  int height = 900;
  bool logX = false;  // non-positive x values are dropped on a log axis
  bool logY = false;
  // Axis ranges; NaN means fit the data.
  double xMin = std::numeric_limits<double>::quiet_NaN();
  double xMax = std::numeric_limits<double>::quiet_NaN();
  double yMin = std::numeric_limits<double>::quiet_NaN();
  double yMax = std::numeric_limits<double>::quiet_NaN();
  // A legend is drawn when more than one curve carries a label.
  LegendCorner legend = LegendCorner::Auto;
};

}  // namespace silodem::render
