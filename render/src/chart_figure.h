#pragma once
// Internal: a vtkChartXY in its own renderer, styled from a PlotFrame. Shared by line plots and
// histograms so that every chart looks the same.

#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

#include "silodem/render/line_plot_figure.h"
#include "silodem/render/plot_frame.h"
#include "text_style.h"

class vtkChartXY;
class vtkRenderer;

namespace silodem::render::detail {

class ChartFigure {
 public:
  explicit ChartFigure(const PlotFrame& frame);

  // Adds the curve's finite points (and, on log axes, positive ones). Returns false, adding
  // nothing, when no point is left. `index` picks the default colour.
  bool addCurve(const Curve& curve, std::size_t index);

  // Adds a filled band between y = base and the curve (histograms), drawn under the lines.
  bool addArea(const std::vector<double>& x, const std::vector<double>& y, double base,
               const Rgb& colour, double opacity);

  // Sets axes, legend and the "no data" note, then writes the PNG.
  void write(const std::filesystem::path& png, OffscreenContext* context);

  vtkChartXY* chart() { return chart_; }
  const FontSizes& fonts() const { return fonts_; }
  double scale() const { return scale_; }

 private:
  PlotFrame frame_;
  FontSizes fonts_;
  double scale_;
  vtkSmartPointer<vtkChartXY> chart_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::array<double, 4> bounds_;  // xmin, xmax, ymin, ymax of what was added
  int curves_ = 0;
  int labelled_ = 0;
  int series_ = 0;  // unique column names
};

// True when x is usable on an axis of this kind.
bool plottable(double x, bool log);

}  // namespace silodem::render::detail
