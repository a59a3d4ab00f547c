#include "chart_figure.h"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPlotPoints.h>
#include <vtkRect.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "number_text.h"
#include "silodem/render/png_output.h"

namespace silodem::render::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

vtkSmartPointer<vtkDoubleArray> column(const std::string& name, const std::vector<double>& v) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name.c_str());
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

int penType(LineStyle s) {
  switch (s) {
    case LineStyle::Dashed: return vtkPen::DASH_LINE;
    case LineStyle::Dotted: return vtkPen::DOT_LINE;
    case LineStyle::DashDot: return vtkPen::DASH_DOT_LINE;
    case LineStyle::None: return vtkPen::NO_PEN;
    case LineStyle::Solid: break;
  }
  return vtkPen::SOLID_LINE;
}

int markerStyle(Marker m) {
  switch (m) {
    case Marker::Circle: return vtkPlotPoints::CIRCLE;
    case Marker::Square: return vtkPlotPoints::SQUARE;
    case Marker::Diamond: return vtkPlotPoints::DIAMOND;
    case Marker::Cross: return vtkPlotPoints::CROSS;
    case Marker::Plus: return vtkPlotPoints::PLUS;
    case Marker::None: break;
  }
  return vtkPlotPoints::NONE;
}

void styleAxis(vtkAxis* axis, const std::string& title, bool log, const FontSizes& fonts) {
  axis->SetTitle(title);
  setFont(axis->GetTitleProperties(), fonts.axisTitle, true);
  setFont(axis->GetLabelProperties(), fonts.axisLabels);
  axis->GetGridPen()->SetColor(225, 225, 225);
  axis->SetLogScale(log);
}

// Always a fixed range: VTK 9.1 draws no plot at all on a log axis left to AUTO, and its
// automatic linear range puts the extreme points on the frame. The frame's ends win; missing
// ends come from the data, padded; VTK then picks nice ticks inside. Returns {lo, hi}.
std::array<double, 2> axisRange(double lo, double hi, double dataLo, double dataHi, bool log) {
  if (!(dataLo <= dataHi)) {  // no data
    dataLo = log ? 1.0 : 0.0;
    dataHi = log ? 10.0 : 1.0;
  }
  if (log) {
    if (!std::isfinite(lo) || !(lo > 0.0)) lo = dataLo / 1.6;
    if (!std::isfinite(hi)) hi = dataHi * 1.6;
    if (!(hi > lo)) hi = lo * 10.0;
  } else {
    const double a = std::isfinite(lo) ? std::min(lo, dataLo) : dataLo;
    const double b = std::isfinite(hi) ? std::max(hi, dataHi) : dataHi;
    double span = b - a, pad = 0.05;
    if (!(span > 0.0)) {  // a flat line or a single point: open the axis around it
      span = std::max(std::abs(b) * 0.2, 1.0);
      pad = 0.5;
    }
    if (!std::isfinite(lo)) lo = a - pad * span;
    if (!std::isfinite(hi)) hi = b + pad * span;
    if (!(hi > lo)) hi = lo + span;
  }
  return {lo, hi};
}

void fixAxis(vtkAxis* axis, const std::array<double, 2>& r, bool log) {
  axis->SetBehavior(vtkAxis::FIXED);
  if (log)
    axis->SetUnscaledRange(r[0], r[1]);
  else
    axis->SetRange(r[0], r[1]);
}

}  // namespace

void placeChart(vtkChart* chart, int width, int height) {
  // Room around the chart so that the title and the outer tick labels are never clipped.
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  chart->SetLayoutStrategy(vtkChart::FILL_RECT);
  chart->SetSize(vtkRectf(0.01f * w, 0.015f * h, 0.955f * w, 0.95f * h));
  chart->SetRenderEmpty(true);  // axes and title even with nothing to plot
}

bool plottable(double x, bool log) { return std::isfinite(x) && (!log || x > 0.0); }

PlotFrame supersampled(const PlotFrame& frame) {
  PlotFrame f = frame;
  f.width = std::max(frame.width, 1) * kChartSupersample;
  f.height = std::max(frame.height, 1) * kChartSupersample;
  return f;
}

ChartFigure::ChartFigure(const PlotFrame& frame, double lookScale)
    : width_(frame.width),
      height_(frame.height),
      frame_(supersampled(frame)),
      fonts_(fontSizesFor(static_cast<int>(frame_.width * lookScale), static_cast<int>(frame_.height * lookScale))),
      scale_(std::clamp(std::min(frame_.width * lookScale / 1200.0, frame_.height * lookScale / 900.0), 0.55,
                        2.5 * kChartSupersample)),
      chart_(vtkSmartPointer<vtkChartXY>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()),
      bounds_{kInf, -kInf, kInf, -kInf} {
  renderer_->SetBackground(1, 1, 1);
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(chart_);
  renderer_->AddActor(actor);
}

bool ChartFigure::addCurve(const Curve& curve, std::size_t index) {
  Item item;
  item.curve = curve;
  if (curve.legendOnly) {
    if (curve.label.empty()) return false;
    item.legendOnly = true;
    item.curve.colour = curve.colour.value_or(paletteColour(index));
    items_.push_back(std::move(item));
    ++labelled_;
    return true;
  }
  item.curve.x.clear();
  item.curve.y.clear();
  item.curve.yErr.clear();
  item.curve.colour = curve.colour.value_or(paletteColour(index));
  std::vector<double> err;  // of the kept points
  const std::size_t n = std::min(curve.x.size(), curve.y.size());
  for (std::size_t i = 0; i < n; ++i)
    if (plottable(curve.x[i], frame_.logX) && plottable(curve.y[i], frame_.logY)) {
      item.curve.x.push_back(curve.x[i]);
      item.curve.y.push_back(curve.y[i]);
      bounds_[0] = std::min(bounds_[0], curve.x[i]);
      bounds_[1] = std::max(bounds_[1], curve.x[i]);
      bounds_[2] = std::min(bounds_[2], curve.y[i]);
      bounds_[3] = std::max(bounds_[3], curve.y[i]);
      err.push_back(i < curve.yErr.size() ? curve.yErr[i] : kNaN);
    }
  if (item.curve.x.empty()) return false;
  if (!curve.yErr.empty()) addUncertainty(curve, item.curve, err);
  // A lone point cannot draw a line: show it as a marker.
  if (item.curve.marker == Marker::None &&
      (item.curve.line == LineStyle::None || item.curve.x.size() == 1))
    item.curve.marker = Marker::Circle;
  items_.push_back(std::move(item));
  ++curves_;
  if (!curve.label.empty()) ++labelled_;
  return true;
}

void ChartFigure::addUncertainty(const Curve& curve, const Curve& kept, const std::vector<double>& err) {
  Item band;
  band.area = true;
  band.opacity = 0.22;
  band.curve.colour = kept.colour;
  for (std::size_t i = 0; i < kept.x.size(); ++i) {
    const double e = err[i];
    if (!(std::isfinite(e) && e > 0)) {
      if (curve.errorBand) {  // the band narrows to the curve there
        band.curve.x.push_back(kept.x[i]);
        band.curve.y.push_back(kept.y[i]);
        band.lower.push_back(kept.y[i]);
      }
      continue;
    }
    const double lo = kept.y[i] - e, hi = kept.y[i] + e;
    // On a log axis a bar reaching zero or below is cut at the curve: that side is no scale.
    const double shownLo = plottable(lo, frame_.logY) ? lo : kept.y[i];
    bounds_[2] = std::min(bounds_[2], shownLo);
    bounds_[3] = std::max(bounds_[3], hi);
    if (curve.errorBand) {
      band.curve.x.push_back(kept.x[i]);
      band.curve.y.push_back(hi);
      band.lower.push_back(shownLo);
      continue;
    }
    Item bar;
    bar.curve.colour = kept.colour;
    bar.curve.lineWidth = std::max(1.5f, 0.6f * kept.lineWidth);
    bar.curve.x = {kept.x[i], kept.x[i]};
    bar.curve.y = {shownLo, hi};
    items_.push_back(std::move(bar));
  }
  if (curve.errorBand && band.curve.x.size() >= 2) items_.push_back(std::move(band));
}

bool ChartFigure::addArea(const std::vector<double>& x, const std::vector<double>& y, double base,
                          const Rgb& colour, double opacity) {
  Item item;
  item.area = true;
  item.base = base;
  item.opacity = std::clamp(opacity, 0.0, 1.0);
  item.curve.colour = colour;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (plottable(x[i], frame_.logX) && std::isfinite(y[i])) {
      item.curve.x.push_back(x[i]);
      item.curve.y.push_back(y[i]);
    }
  if (item.curve.x.size() < 2) return false;
  items_.push_back(std::move(item));
  return true;
}

void ChartFigure::buildCurve(const Curve& c) {
  const Rgb colour = *c.colour;
  const float width = static_cast<float>(std::max(1.0, c.lineWidth * scale_));
  const bool patterned = c.line == LineStyle::Dashed || c.line == LineStyle::Dotted ||
                         c.line == LineStyle::DashDot;
  auto addTable = [&](const std::vector<double>& x, const std::vector<double>& y, int type) {
    const int id = series_++;
    vtkNew<vtkTable> table;
    table->AddColumn(column("x" + std::to_string(id), x));
    table->AddColumn(column("y" + std::to_string(id), y));
    vtkPlot* plot = chart_->AddPlot(type);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(colour.r, colour.g, colour.b, 255);
    plot->SetWidth(width);
    plot->SetTooltipLabelFormat("");
    plot->SetLegendVisibility(false);
    return plot;
  };

  if (c.line != LineStyle::None && c.x.size() >= 2) {
    // Dashes are cut by us, in plot pixels, and drawn with a solid pen: VTK's own patterns are
    // fixed at a few window pixels and a dotted line comes out as faint hatching.
    std::vector<double> x, y;
    const auto [plotW, plotH] = plotPixels();
    dashCurve(c.x, c.y, c.line, width, range_, frame_.logX, frame_.logY, plotW, plotH, x, y);
    vtkPlot* line = addTable(x, y, vtkChart::LINE);
    line->GetPen()->SetLineType(vtkPen::SOLID_LINE);
    if (auto* points = vtkPlotPoints::SafeDownCast(line)) points->SetMarkerStyle(vtkPlotPoints::NONE);
    if (!patterned && !c.label.empty() && c.marker == Marker::None) {
      line->SetLabel(c.label);
      line->SetLegendVisibility(true);
      return;
    }
  }
  if (c.marker != Marker::None) {
    vtkPlot* dots = addTable(c.x, c.y, vtkChart::POINTS);
    if (auto* points = vtkPlotPoints::SafeDownCast(dots)) {
      points->SetMarkerStyle(markerStyle(c.marker));
      points->SetMarkerSize(static_cast<float>(std::max(6.0, 11.0 * scale_)));
    }
  }
  if (!c.label.empty()) buildLegendProxy(c);
}

// The legend entry of a dashed or marked curve: a plot with VTK's own pen pattern and marker,
// whose two points lie far outside the fixed axes, so that only its legend sample shows.
void ChartFigure::buildLegendProxy(const Curve& c) {
  const auto far = [](double lo, double hi, bool log) {
    return log ? lo / 1e6 : lo - 1e3 * (hi - lo);
  };
  const double x0 = far(range_[0], range_[1], frame_.logX), y0 = far(range_[2], range_[3], frame_.logY);
  const int id = series_++;
  vtkNew<vtkTable> table;
  const double x1 = frame_.logX ? x0 * 2.0 : x0 + 1e-3 * (range_[1] - range_[0]);
  table->AddColumn(column("x" + std::to_string(id), {x0, x1}));
  table->AddColumn(column("y" + std::to_string(id), {y0, y0}));
  vtkPlot* plot = chart_->AddPlot(c.line == LineStyle::None ? vtkChart::POINTS : vtkChart::LINE);
  plot->SetInputData(table, 0, 1);
  const Rgb colour = *c.colour;
  plot->SetColor(colour.r, colour.g, colour.b, 255);
  plot->SetWidth(static_cast<float>(std::max(1.0, c.lineWidth * scale_)));
  plot->GetPen()->SetLineType(penType(c.line));
  if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
    points->SetMarkerStyle(markerStyle(c.marker));
    points->SetMarkerSize(static_cast<float>(std::max(6.0, 11.0 * scale_)));
  }
  plot->SetLabel(c.label);
  plot->SetLegendVisibility(true);
  plot->SetTooltipLabelFormat("");
}

void ChartFigure::buildArea(const Item& a) {
  const int id = series_++;
  vtkNew<vtkTable> table;
  const std::string sx = "ax" + std::to_string(id), slo = "alo" + std::to_string(id),
                    shi = "ahi" + std::to_string(id);
  table->AddColumn(column(sx, a.curve.x));
  table->AddColumn(column(slo, a.lower.empty() ? std::vector<double>(a.curve.x.size(), a.base) : a.lower));
  table->AddColumn(column(shi, a.curve.y));
  auto* area = vtkPlotArea::SafeDownCast(chart_->AddPlot(vtkChart::AREA));
  if (!area) return;
  area->SetInputData(table);
  area->SetInputArray(0, sx);
  area->SetInputArray(1, slo);
  area->SetInputArray(2, shi);
  const Rgb c = *a.curve.colour;
  area->SetColor(c.r, c.g, c.b, static_cast<unsigned char>(a.opacity * 255));
  area->SetLegendVisibility(false);
}

// The corner whose legend-sized box holds the fewest data points (lines sampled along their
// segments, fills down to their base), so that the legend hides as little as possible.
LegendCorner ChartFigure::chooseLegendCorner() const {
  std::size_t entries = 0, longest = 0;
  for (const Item& it : items_)
    if (!it.area && !it.curve.label.empty()) {
      ++entries;
      longest = std::max(longest, it.curve.label.size());
    }
  const auto [plotW, plotH] = plotPixels();
  const double boxW = std::min(0.9, (60 * scale_ + 0.62 * fonts_.legend * longest + 20 * scale_) / plotW);
  const double boxH = std::min(0.9, (entries * 1.3 * fonts_.legend + 12 * scale_) / plotH);
  auto nx = [&](double x) {
    return frame_.logX ? (std::log10(x) - std::log10(range_[0])) / (std::log10(range_[1]) - std::log10(range_[0]))
                       : (x - range_[0]) / (range_[1] - range_[0]);
  };
  auto ny = [&](double y) {
    return frame_.logY ? (std::log10(y) - std::log10(range_[2])) / (std::log10(range_[3]) - std::log10(range_[2]))
                       : (y - range_[2]) / (range_[3] - range_[2]);
  };
  const LegendCorner order[4] = {LegendCorner::TopRight, LegendCorner::TopLeft, LegendCorner::BottomRight,
                                 LegendCorner::BottomLeft};
  std::size_t count[4] = {0, 0, 0, 0};
  auto tally = [&](double u, double v) {
    if (!std::isfinite(u) || !std::isfinite(v)) return;
    const bool right = u > 1.0 - boxW, left = u < boxW, top = v > 1.0 - boxH, bottom = v < boxH;
    count[0] += right && top;
    count[1] += left && top;
    count[2] += right && bottom;
    count[3] += left && bottom;
  };
  for (const Item& it : items_) {
    if (it.legendOnly) continue;
    const auto& x = it.curve.x;
    const auto& y = it.curve.y;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double u = nx(x[i]), v = ny(y[i]);
      if (it.area) {
        const double b = ny(it.base);
        for (int k = 0; k <= 10; ++k) tally(u, b + (v - b) * k / 10.0);
      } else {
        tally(u, v);
        if (i + 1 < x.size() && it.curve.line != LineStyle::None) {
          const double u2 = nx(x[i + 1]), v2 = ny(y[i + 1]);
          for (int k = 1; k < 10; ++k) tally(u + (u2 - u) * k / 10.0, v + (v2 - v) * k / 10.0);
        }
      }
    }
  }
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (count[k] < count[best]) best = k;
  return order[best];
}

std::array<double, 2> ChartFigure::plotPixels() const {
  if (plotArea_[2] > 0.0) return {plotArea_[2], plotArea_[3]};
  return {0.86 * frame_.width, 0.8 * frame_.height};
}

void ChartFigure::setPlotArea(const std::array<double, 4>& rect) { plotArea_ = rect; }

void ChartFigure::hideAxes() { axesHidden_ = true; }

void ChartFigure::useLogTicks(double yFrom) {
  logTicks_ = true;
  logTicksFromY_ = yFrom;
}

vtkRenderer* ChartFigure::build() {
  if (plotArea_[2] > 0.0) {
    chart_->SetLayoutStrategy(vtkChart::AXES_TO_RECT);
    chart_->SetSize(vtkRectf(static_cast<float>(plotArea_[0]), static_cast<float>(plotArea_[1]),
                             static_cast<float>(plotArea_[2]), static_cast<float>(plotArea_[3])));
    chart_->SetRenderEmpty(true);
  } else {
    placeChart(chart_, frame_.width, frame_.height);
  }
  chart_->SetTitle(frame_.title);
  setFont(chart_->GetTitleProperties(), fonts_.title, true);
  vtkAxis* xAxis = chart_->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* yAxis = chart_->GetAxis(vtkAxis::LEFT);
  styleAxis(xAxis, frame_.xLabel, frame_.logX, fonts_);
  styleAxis(yAxis, frame_.yLabel, frame_.logY, fonts_);
  const auto xr = axisRange(frame_.xMin, frame_.xMax, bounds_[0], bounds_[1], frame_.logX);
  const auto yr = axisRange(frame_.yMin, frame_.yMax, bounds_[2], bounds_[3], frame_.logY);
  range_ = {xr[0], xr[1], yr[0], yr[1]};
  fixAxis(xAxis, xr, frame_.logX);
  fixAxis(yAxis, yr, frame_.logY);
  const bool exact = plotArea_[2] > 0.0;
  if (!frame_.logX)
    niceTicks(xAxis, xr[0], xr[1], exact ? plotArea_[2] : 0.84 * frame_.width, fonts_.axisLabels, true);
  if (!frame_.logY)
    niceTicks(yAxis, yr[0], yr[1], exact ? plotArea_[3] : 0.78 * frame_.height, fonts_.axisLabels, false);
  const auto [plotW, plotH] = plotPixels();
  if (logTicks_ && frame_.logX) logTicks(xAxis, xr[0], xr[1], plotW, fonts_.axisLabels, true);
  if (logTicks_ && frame_.logY) logTicks(yAxis, yr[0], yr[1], plotH, fonts_.axisLabels, false, logTicksFromY_);
  if (axesHidden_)
    for (vtkAxis* axis : {xAxis, yAxis}) {
      axis->SetAxisVisible(false);
      axis->SetTicksVisible(false);
      axis->SetLabelsVisible(false);
      axis->SetTitleVisible(false);
      axis->SetGridVisible(false);
    }

  for (const Item& item : items_) {
    if (item.area)
      buildArea(item);
    else if (item.legendOnly)
      buildLegendProxy(item.curve);
    else
      buildCurve(item.curve);
  }

  if (curves_ == 0 && !axesHidden_) {
    // VTK draws no axes without a visible plot: add an invisible one inside the frame.
    Curve frameOnly;
    frameOnly.colour = Rgb{255, 255, 255};
    frameOnly.x = {xr[0], xr[1]};
    frameOnly.y = {yr[0], yr[1]};
    buildCurve(frameOnly);
    chart_->GetPlot(chart_->GetNumberOfPlots() - 1)->SetColor(255, 255, 255, 0);
    note_ = vtkSmartPointer<vtkTextActor>::New();
    note_->SetInput("no data");
    setFont(note_->GetTextProperty(), fonts_.title);
    note_->GetTextProperty()->SetColor(0.45, 0.45, 0.45);
    note_->GetTextProperty()->SetJustificationToCentered();
    note_->GetTextProperty()->SetVerticalJustificationToCentered();
    note_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    note_->SetPosition(0.5, 0.5);
    renderer_->AddActor2D(note_);
  }

  chart_->SetShowLegend(labelled_ > (axesHidden_ ? 0 : 1));  // a legend panel shows even one entry
  if (vtkChartLegend* legend = chart_->GetLegend()) {
    const LegendCorner corner = frame_.legend == LegendCorner::Auto ? chooseLegendCorner() : frame_.legend;
    const bool right = corner == LegendCorner::TopRight || corner == LegendCorner::BottomRight;
    const bool top = corner == LegendCorner::TopRight || corner == LegendCorner::TopLeft;
    legend->SetPadding(static_cast<int>(std::max(5.0, 8.0 * scale_)));
    legend->SetHorizontalAlignment(right ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT);
    legend->SetVerticalAlignment(top ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
    legend->SetLabelSize(fonts_.legend);
    setFont(legend->GetLabelProperties(), fonts_.legend);
    legend->SetSymbolWidth(static_cast<int>(60 * scale_));
    legend->GetBrush()->SetColor(255, 255, 255, 230);
    if (axesHidden_) legend->GetPen()->SetColor(255, 255, 255, 0);  // the panel is the legend's box
  }
  return renderer_;
}

void ChartFigure::write(const std::filesystem::path& png, OffscreenContext* context) {
  build();
  renderToPng(renderer_.GetPointer(), width_, height_, png, context, kChartSupersample);
}

}  // namespace silodem::render::detail
