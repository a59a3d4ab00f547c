#pragma once
// Internal: a vtkChartXY in its own renderer, styled from a PlotFrame. Shared by line plots,
// histograms and the panels of the Pareto figure so that every chart looks the same.

#include <vtkAxis.h>
#include <vtkChartXY.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

#include <array>
#include <string>
#include <vector>

#include "silodem/render/line_plot_figure.h"
#include "silodem/render/plot_frame.h"
#include "chart_dashes.h"
#include "chart_ticks.h"
#include "text_style.h"

namespace silodem::render::detail {

// Charts could be drawn at this many times their size and averaged down (smooth lines without
// multisampling, see offscreen_context.cpp). Kept at 1: VTK sizes its dash patterns and tick
// density in window pixels, so at 2 dotted fit lines fade to a pale blur and ticks crowd.
inline constexpr int kChartSupersample = 1;

// The frame as laid out in the supersampled window: every pixel size multiplied.
PlotFrame supersampled(const PlotFrame& frame);

class ChartFigure {
 public:
  // `lookScale` multiplies the text, lines and markers this frame size would get: a panel of a
  // grid is seen at the scale of the whole figure, so it needs larger type than its size implies.
  explicit ChartFigure(const PlotFrame& frame, double lookScale = 1.0);

  // Keeps the curve's finite points (and, on log axes, positive ones). Returns false, adding
  // nothing, when no point is left. `index` picks the default colour.
  bool addCurve(const Curve& curve, std::size_t index);

  // A filled band between y = base and the curve (histograms). Items are drawn in the order
  // they were added, so add fills before the outlines that go on top.
  bool addArea(const std::vector<double>& x, const std::vector<double>& y, double base,
               const Rgb& colour, double opacity);

  // Puts the corners of the axes exactly on this rectangle (x, y, width, height in pixels of the
  // renderer, from its bottom left), leaving the labels outside it, instead of fitting axes and
  // labels into the frame: a panel figure must know where the data land, to label lines in it.
  void setPlotArea(const std::array<double, 4>& rect);

  // No axes, ticks, grid or "no data" note: a panel that shows only the legend.
  void hideAxes();

  // Log axes get logTicks() instead of VTK's own ticks, which label 2 and 5 of every decade and
  // crowd a small panel. No y ticks below `yFrom`: there the axis is no scale (e.g. a row of
  // zero values drawn under the data).
  void useLogTicks(double yFrom = 0.0);

  // Fixes the axes and builds the plots, legend and "no data" note into the renderer returned,
  // without drawing (a panel figure lays several out in one window). Call once.
  vtkRenderer* build();

  // build(), then writes the PNG.
  void write(const std::filesystem::path& png, OffscreenContext* context);

 private:
  struct Item {
    Curve curve;            // filtered; for an area: x, y = top
    bool area = false;
    bool legendOnly = false;
    double base = 0.0;      // area only
    std::vector<double> lower;  // area only: a lower edge per point instead of `base`
    double opacity = 1.0;   // area only
  };
  // The error bars or band of `curve` (filtered as `kept`, its finite points) as items.
  void addUncertainty(const Curve& curve, const Curve& kept, const std::vector<double>& err);
  void buildCurve(const Curve& c);
  void buildArea(const Item& a);
  void buildLegendProxy(const Curve& c);
  LegendCorner chooseLegendCorner() const;
  // Size of the plot area in pixels: exact when setPlotArea was called, else a close estimate.
  std::array<double, 2> plotPixels() const;

  std::vector<Item> items_;
  std::array<double, 4> range_{};  // the axes as fixed in write(): xlo, xhi, ylo, yhi

  int width_, height_;  // of the PNG
  PlotFrame frame_;     // supersampled
  FontSizes fonts_;
  double scale_;
  vtkSmartPointer<vtkChartXY> chart_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkTextActor> note_;
  std::array<double, 4> plotArea_{};  // x, y, w, h; w = 0: laid out by VTK inside the frame
  bool axesHidden_ = false;
  bool logTicks_ = false;
  double logTicksFromY_ = 0.0;
  std::array<double, 4> bounds_;  // xmin, xmax, ymin, ymax of what was added
  int curves_ = 0;
  int labelled_ = 0;
  int series_ = 0;  // unique column names
};

// Lays the chart out inside the image with margins (FILL_RECT), axes drawn even when empty.
void placeChart(vtkChart* chart, int width, int height);

// True when x is usable on an axis of this kind.
bool plottable(double x, bool log);

}  // namespace silodem::render::detail
