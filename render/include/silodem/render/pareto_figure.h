#pragma once
// Cost against error, one log-log panel per measured quantity: each run a marker in the colour
// and shape of its group (e.g. the setting that was varied), the Pareto front (the runs that no
// cheaper run beats) as a line, the noise floor as a dashed line, 1-sigma error bars. The panels
// share one cost range, so that a run stands at the same x in every panel, and one legend (the
// groups drawn, the line styles used) in the cell after the last panel.

#include <array>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "silodem/render/colour.h"
#include "silodem/render/line_plot_figure.h"

namespace silodem::render {

class OffscreenContext;

// A legend entry: how the runs of one group are drawn.
struct ParetoGroup {
  std::string label;
  Rgb colour;
  Marker marker = Marker::Circle;
};

struct ParetoPoint {
  std::size_t group = 0;  // index into the groups; out of range: not drawn
  double cost = std::numeric_limits<double>::quiet_NaN();   // > 0, else not drawn
  double error = std::numeric_limits<double>::quiet_NaN();  // >= 0, else not drawn; 0: see zeroError
  double sigma = std::numeric_limits<double>::quiet_NaN();  // 1-sigma of the error; NaN: no bar
};

struct ParetoPanel {
  std::string title;
  std::string errorLabel;  // y axis title; empty: ParetoFigureOptions::errorLabel
  std::vector<ParetoPoint> points;
  std::vector<std::pair<double, double>> front;  // (cost, error), by increasing cost
  double noiseFloor = std::numeric_limits<double>::quiet_NaN();  // dashed line; NaN: none
};

struct ParetoFigureOptions {
  std::string title;
  std::string costLabel = "wall time of the run (s)";
  std::string errorLabel = "relative error (1)";
  std::string frontLabel = "Pareto front";
  std::string noiseLabel = "replica noise";  // on the dashed line and in the legend
  int columns = 3;
  int panelWidth = 720;  // pixels of one grid cell
  int panelHeight = 600;
};

// Where a panel's data landed in the image, for captions and tests.
struct ParetoPanelLayout {
  // The axes' corners in image pixels, counted from the bottom left as VTK image data are.
  double left = 0, bottom = 0, right = 0, top = 0;
  double costMin = 0, costMax = 0, errorMin = 0, errorMax = 0;  // the (log) axis ranges
  // Errors of exactly 0 cannot stand on a log axis: they are drawn at this height, on a dotted
  // line marked "0" half-way between the two decades under the panel's smallest non-zero value
  // (the axis has no ticks below it). NaN: the panel has no zero.
  double zeroError = std::numeric_limits<double>::quiet_NaN();
  std::size_t drawn = 0;  // markers
};

struct ParetoFigureInfo {
  int width = 0, height = 0;
  std::vector<ParetoPanelLayout> panels;
  // Image pixel (x, y from the bottom left) of a data point of panel `panel`; an error of 0 maps
  // to the panel's zeroError. NaN when the panel does not exist or the point lies off its axes.
  std::array<double, 2> pixel(std::size_t panel, double cost, double error) const;
};

// Writes the figure to `png`: panels in a grid of options.columns, the legend in the cell after
// the last panel. Panels without a single drawable point keep their frame with a "no data" note.
// Throws RenderError if the picture cannot be made.
ParetoFigureInfo renderParetoFigure(const std::vector<ParetoGroup>& groups, const std::vector<ParetoPanel>& panels,
                                    const ParetoFigureOptions& options, const std::filesystem::path& png,
                                    OffscreenContext* context = nullptr);

}  // namespace silodem::render
