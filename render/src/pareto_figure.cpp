#include "silodem/render/pareto_figure.h"

#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "chart_figure.h"
#include "silodem/render/png_output.h"
#include "silodem/render/render_error.h"
#include "text_style.h"

namespace silodem::render {

namespace {

using detail::ChartFigure;
using detail::FontSizes;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The panels are laid out in PNG pixels; a supersampled chart would need them multiplied.
static_assert(detail::kChartSupersample == 1, "pareto panels assume charts drawn at 1x");

// Every panel gets the type of a full 1200 x 900 figure, a little larger: the grid is seen at
// about the width of one such figure, so its text must not shrink with the cells.
constexpr double kTextScale = 1.1;

const Rgb kFrontColour{30, 30, 30};
const Rgb kNoiseColour{110, 110, 110};
const Rgb kZeroColour{140, 140, 140};

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

// Fraction of the way from lo to hi on a log axis.
double along(double v, double lo, double hi) { return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)); }

// Opens [lo, hi] around its geometric middle until it spans at least `decades`.
void atLeastDecades(double& lo, double& hi, double decades) {
  const double span = std::log10(hi / lo);
  if (span >= decades) return;
  const double grow = std::pow(10.0, 0.5 * (decades - span));
  lo /= grow;
  hi *= grow;
}

struct Grid {
  int columns, rows, cellW, cellH, titleBand, width, height;
  FontSizes fonts;
  double left, bottom, right, top;  // margins of the plot area inside a cell, pixels
  double lookScale;

  // Bottom-left corner of cell i in image pixels.
  std::array<double, 2> cellOrigin(std::size_t i) const {
    const int col = static_cast<int>(i % columns), row = static_cast<int>(i / columns);
    return {double(col * cellW), double(height - titleBand - (row + 1) * cellH)};
  }
};

Grid gridFor(std::size_t panels, const ParetoFigureOptions& o) {
  Grid g{};
  g.columns = std::max(1, o.columns);
  g.cellW = std::max(200, o.panelWidth);
  g.cellH = std::max(160, o.panelHeight);
  g.rows = static_cast<int>((panels + 1 + g.columns - 1) / g.columns);  // + the legend cell
  g.lookScale = kTextScale / std::min(g.cellW / 1200.0, g.cellH / 900.0);
  g.fonts = detail::fontSizesFor(static_cast<int>(g.cellW * g.lookScale), static_cast<int>(g.cellH * g.lookScale));
  g.titleBand = o.title.empty() ? 0 : static_cast<int>(2.0 * g.fonts.title);
  g.width = g.columns * g.cellW;
  g.height = g.rows * g.cellH + g.titleBand;
  // Room for what VTK draws outside the axes: tick labels such as "10^-3", the axis titles, and
  // the panel title above, which we draw ourselves.
  g.left = 3.4 * g.fonts.axisLabels + 1.7 * g.fonts.axisTitle;
  g.bottom = 1.6 * g.fonts.axisLabels + 1.9 * g.fonts.axisTitle;
  g.top = 1.9 * g.fonts.axisTitle;
  g.right = 1.8 * g.fonts.axisLabels;
  return g;
}

vtkSmartPointer<vtkTextActor> text(const std::string& s, int size, bool bold, const Rgb& colour, double x, double y) {
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->SetInput(s.c_str());
  detail::setFont(t->GetTextProperty(), size, bold);
  const auto c = colour.unit();
  t->GetTextProperty()->SetColor(c[0], c[1], c[2]);
  t->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
  t->GetPositionCoordinate()->SetValue(x, y);
  return t;
}

bool drawable(const ParetoPoint& pt, std::size_t groups) {
  return pt.group < groups && positive(pt.cost) && std::isfinite(pt.error) && pt.error >= 0.0;
}

// The error axis of one panel: its range and where zero errors go. All NaN when the panel has
// no marker to draw (its frame then says "no data").
struct ErrorAxis {
  double lo = kNaN, hi = kNaN, zero = kNaN;
};

ErrorAxis errorAxisFor(const ParetoPanel& p, std::size_t groups) {
  double lo = INFINITY, hi = -INFINITY;
  bool zeros = false, any = false;
  auto take = [&](double v) {
    if (positive(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  };
  for (const ParetoPoint& pt : p.points) {
    if (!drawable(pt, groups)) continue;
    any = true;
    zeros = zeros || pt.error == 0.0;
    take(pt.error);
    if (positive(pt.sigma)) hi = std::max(hi, pt.error + pt.sigma);
  }
  ErrorAxis a;
  if (!any) return a;
  for (const auto& [cost, error] : p.front)
    if (positive(cost)) {
      zeros = zeros || error == 0.0;
      take(error);
    }
  take(p.noiseFloor);
  if (!(hi >= lo)) lo = hi = 1e-6;  // only zeros
  if (zeros) {
    // Half-way between two decades: never on a decade's tick label.
    a.zero = std::pow(10.0, std::floor(std::log10(lo)) - 0.5);
    lo = a.zero;
  }
  a.lo = lo / std::pow(10.0, 0.35);
  a.hi = hi * 2.5;
  atLeastDecades(a.lo, a.hi, 2.0);
  return a;
}

// A line across the whole cost axis at height y.
Curve level(double y, double costLo, double costHi, const Rgb& colour, LineStyle style, float width) {
  Curve c;
  c.colour = colour;
  c.line = style;
  c.lineWidth = width;
  c.x = {costLo, std::sqrt(costLo * costHi), costHi};
  c.y = {y, y, y};
  return c;
}

// One cost range for all panels: a run's cost is the same whatever the quantity.
std::array<double, 2> costRange(const std::vector<ParetoGroup>& groups, const std::vector<ParetoPanel>& panels) {
  double lo = INFINITY, hi = -INFINITY;
  auto take = [&](double cost) {
    if (!positive(cost)) return;
    lo = std::min(lo, cost);
    hi = std::max(hi, cost);
  };
  for (const ParetoPanel& p : panels) {
    for (const ParetoPoint& pt : p.points)
      if (drawable(pt, groups.size())) take(pt.cost);
    for (const auto& [cost, error] : p.front) take(cost);
  }
  if (!(hi >= lo)) lo = hi = 1.0;
  lo /= 1.6;
  hi *= 1.6;
  atLeastDecades(lo, hi, 1.0);
  return {lo, hi};
}

// A panel's curves, back to front: error bars, the zero line, the noise floor, the front, then
// the markers on top. Counts the markers into `drawn` and marks the groups that got some.
std::vector<Curve> panelCurves(const ParetoPanel& p, const std::vector<ParetoGroup>& groups, const ErrorAxis& axis,
                               const std::array<double, 2>& cost, std::size_t& drawn, std::vector<bool>& groupDrawn) {
  std::vector<Curve> curves;
  if (!std::isfinite(axis.lo)) return curves;  // no marker: nothing else means anything either
  auto shown = [&](double e) { return e == 0.0 ? axis.zero : e; };
  // A bar that reaches below zero ends on the zero line (or the axis): consistent with 0. Never
  // below the zero line: under it the axis is no scale.
  const double barFloor = std::isfinite(axis.zero) ? axis.zero : axis.lo;
  for (const ParetoPoint& pt : p.points) {
    if (!drawable(pt, groups.size()) || !positive(pt.sigma)) continue;
    Curve bar;
    bar.colour = groups[pt.group].colour;
    bar.lineWidth = 2.0f;
    bar.x = {pt.cost, pt.cost};
    bar.y = {std::max(pt.error - pt.sigma, barFloor), std::min(pt.error + pt.sigma, axis.hi)};
    curves.push_back(bar);
  }
  if (std::isfinite(axis.zero)) curves.push_back(level(axis.zero, cost[0], cost[1], kZeroColour, LineStyle::Dotted, 2.0f));
  if (positive(p.noiseFloor))
    curves.push_back(level(p.noiseFloor, cost[0], cost[1], kNoiseColour, LineStyle::Dashed, 2.5f));
  Curve front;
  front.colour = kFrontColour;
  front.lineWidth = 2.5f;
  for (const auto& [c, error] : p.front)
    if (positive(c) && error >= 0.0 && std::isfinite(shown(error))) {
      front.x.push_back(c);
      front.y.push_back(shown(error));
    }
  if (front.x.size() >= 2) curves.push_back(front);  // a front of one run is its marker
  for (std::size_t k = 0; k < groups.size(); ++k) {
    Curve marks;
    marks.colour = groups[k].colour;
    marks.line = LineStyle::None;
    marks.marker = groups[k].marker;
    for (const ParetoPoint& pt : p.points)
      if (pt.group == k && drawable(pt, groups.size())) {
        marks.x.push_back(pt.cost);
        marks.y.push_back(shown(pt.error));
      }
    if (marks.x.empty()) continue;
    drawn += marks.x.size();
    groupDrawn[k] = true;
    curves.push_back(marks);
  }
  return curves;
}

// What is written in window pixels over a panel: its title, the "0" of the zero line where a
// tick label would stand, and the noise floor's name on its line.
void panelLabels(vtkRenderer* overlay, const ParetoPanel& p, const ParetoFigureInfo& info, std::size_t i,
                 const Grid& g, const ParetoFigureOptions& o) {
  const ParetoPanelLayout& layout = info.panels[i];
  auto title = text(p.title, g.fonts.axisTitle, true, Rgb{25, 25, 25}, 0.5 * (layout.left + layout.right),
                    layout.top + 0.55 * g.top);
  title->GetTextProperty()->SetJustificationToCentered();
  title->GetTextProperty()->SetVerticalJustificationToCentered();
  overlay->AddActor2D(title);
  if (layout.drawn == 0) return;
  const double atLeft = layout.costMin * 1.0001;
  if (std::isfinite(layout.zeroError)) {
    auto zero = text("0", g.fonts.axisLabels, false, Rgb{25, 25, 25}, layout.left - 0.5 * g.fonts.axisLabels,
                     info.pixel(i, atLeft, 0.0)[1]);
    zero->GetTextProperty()->SetJustificationToRight();
    zero->GetTextProperty()->SetVerticalJustificationToCentered();
    overlay->AddActor2D(zero);
  }
  const double y = positive(p.noiseFloor) ? info.pixel(i, atLeft, p.noiseFloor)[1] : kNaN;
  if (std::isfinite(y)) {
    // Above the line, at the right; below it when the line runs along the top.
    const int size = std::max(9, static_cast<int>(0.85 * g.fonts.legend));
    const bool above = y + 1.6 * size < layout.top;
    auto label = text(o.noiseLabel, size, false, kNoiseColour, layout.right - 0.4 * size,
                      above ? y + 0.35 * size : y - 0.35 * size);
    label->GetTextProperty()->SetJustificationToRight();
    if (above)
      label->GetTextProperty()->SetVerticalJustificationToBottom();
    else
      label->GetTextProperty()->SetVerticalJustificationToTop();
    overlay->AddActor2D(label);
  }
}

}  // namespace

std::array<double, 2> ParetoFigureInfo::pixel(std::size_t panel, double cost, double error) const {
  if (panel >= panels.size()) return {kNaN, kNaN};
  const ParetoPanelLayout& p = panels[panel];
  if (error == 0.0) error = p.zeroError;
  if (!positive(cost) || !positive(error) || cost < p.costMin || cost > p.costMax || error < p.errorMin ||
      error > p.errorMax)
    return {kNaN, kNaN};
  return {p.left + (p.right - p.left) * along(cost, p.costMin, p.costMax),
          p.bottom + (p.top - p.bottom) * along(error, p.errorMin, p.errorMax)};
}

ParetoFigureInfo renderParetoFigure(const std::vector<ParetoGroup>& groups, const std::vector<ParetoPanel>& panels,
                                    const ParetoFigureOptions& o, const std::filesystem::path& png,
                                    OffscreenContext* context) {
  if (panels.empty()) throw RenderError(png.string() + ": no panels to draw");
  const Grid g = gridFor(panels.size(), o);
  const std::array<double, 2> cost = costRange(groups, panels);

  ParetoFigureInfo info;
  info.width = g.width;
  info.height = g.height;
  std::vector<std::unique_ptr<ChartFigure>> charts;  // they own the renderers until the render
  std::vector<vtkRenderer*> layers;
  vtkNew<vtkRenderer> background;  // white behind the cells
  background->SetBackground(1, 1, 1);
  layers.push_back(background);
  vtkNew<vtkRenderer> overlay;  // titles and line labels, in window pixels, on top
  overlay->SetLayer(1);
  overlay->SetInteractive(0);

  const std::array<double, 4> plotArea{g.left, g.bottom, g.cellW - g.left - g.right, g.cellH - g.bottom - g.top};
  auto addCell = [&](std::size_t i, std::unique_ptr<ChartFigure> chart) {
    const auto origin = g.cellOrigin(i);
    chart->setPlotArea(plotArea);
    vtkRenderer* r = chart->build();
    r->SetViewport(origin[0] / g.width, origin[1] / g.height, (origin[0] + g.cellW) / g.width,
                   (origin[1] + g.cellH) / g.height);
    layers.push_back(r);
    charts.push_back(std::move(chart));
  };

  std::vector<bool> groupDrawn(groups.size(), false);  // the legend lists only these
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const ParetoPanel& p = panels[i];
    const ErrorAxis axis = errorAxisFor(p, groups.size());
    PlotFrame f;
    f.xLabel = o.costLabel;
    f.yLabel = p.errorLabel.empty() ? o.errorLabel : p.errorLabel;
    f.width = g.cellW;
    f.height = g.cellH;
    f.logX = f.logY = true;
    f.xMin = cost[0];
    f.xMax = cost[1];
    f.yMin = axis.lo;
    f.yMax = axis.hi;
    auto chart = std::make_unique<ChartFigure>(f, g.lookScale);
    chart->useLogTicks(std::isfinite(axis.zero) ? axis.zero : 0.0);
    ParetoPanelLayout layout;
    const std::vector<Curve> curves = panelCurves(p, groups, axis, cost, layout.drawn, groupDrawn);
    for (std::size_t k = 0; k < curves.size(); ++k) chart->addCurve(curves[k], k);

    const auto origin = g.cellOrigin(i);
    layout.left = origin[0] + plotArea[0];
    layout.bottom = origin[1] + plotArea[1];
    layout.right = layout.left + plotArea[2];
    layout.top = layout.bottom + plotArea[3];
    layout.costMin = cost[0];
    layout.costMax = cost[1];
    layout.errorMin = std::isfinite(axis.lo) ? axis.lo : 1.0;  // else the chart's default log range
    layout.errorMax = std::isfinite(axis.hi) ? axis.hi : 10.0;
    layout.zeroError = axis.zero;
    info.panels.push_back(layout);
    addCell(i, std::move(chart));
    panelLabels(overlay, p, info, i, g, o);
  }

  // The legend cell: the markers of the groups drawn, then the line styles that occur.
  {
    PlotFrame f;
    f.width = g.cellW;
    f.height = g.cellH;
    f.logX = f.logY = true;
    f.legend = LegendCorner::TopLeft;
    auto legend = std::make_unique<ChartFigure>(f, g.lookScale);
    std::size_t index = 0;
    for (std::size_t k = 0; k < groups.size(); ++k)
      if (groupDrawn[k])  // VTK sizes a legend's marker by the plot's line width, not its marker size
        legend->addCurve(Curve{groups[k].label, {}, {}, groups[k].colour, LineStyle::None, groups[k].marker, 5.0f, true},
                         index++);
    bool anyFront = false, anyNoise = false, anyZero = false;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      if (info.panels[i].drawn == 0) continue;
      anyFront = anyFront || panels[i].front.size() >= 2;
      anyNoise = anyNoise || positive(panels[i].noiseFloor);
      anyZero = anyZero || std::isfinite(info.panels[i].zeroError);
    }
    if (anyFront)
      legend->addCurve(Curve{o.frontLabel, {}, {}, kFrontColour, LineStyle::Solid, Marker::None, 2.5f, true}, index++);
    if (anyNoise)
      legend->addCurve(Curve{o.noiseLabel, {}, {}, kNoiseColour, LineStyle::Dashed, Marker::None, 2.5f, true}, index++);
    if (anyZero)
      legend->addCurve(Curve{"error 0", {}, {}, kZeroColour, LineStyle::Dotted, Marker::None, 2.0f, true}, index++);
    legend->hideAxes();
    addCell(panels.size(), std::move(legend));
  }

  if (!o.title.empty()) {
    auto title = text(o.title, static_cast<int>(1.1 * g.fonts.title), true, Rgb{25, 25, 25}, 0.5 * g.width,
                      g.height - 0.5 * g.titleBand);
    title->GetTextProperty()->SetJustificationToCentered();
    title->GetTextProperty()->SetVerticalJustificationToCentered();
    overlay->AddActor2D(title);
  }
  layers.push_back(overlay);
  renderToPng(layers, g.width, g.height, png, context);
  return info;
}

}  // namespace silodem::render
