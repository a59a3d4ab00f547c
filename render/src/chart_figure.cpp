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
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "silodem/render/png_output.h"

namespace silodem::render::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

// Fixed range from the frame where it gives one, else from the data; left to VTK's nice
// automatic range when the frame gives neither end.
void rangeAxis(vtkAxis* axis, double lo, double hi, double dataLo, double dataHi, bool log) {
  const bool haveLo = std::isfinite(lo), haveHi = std::isfinite(hi);
  if (!haveLo && !haveHi) {
    axis->SetBehavior(vtkAxis::AUTO);
    return;
  }
  if (!(dataLo <= dataHi)) {  // no data
    dataLo = log ? 1.0 : 0.0;
    dataHi = log ? 10.0 : 1.0;
  }
  if (log) {
    if (!haveLo) lo = dataLo / 1.25;
    if (!haveHi) hi = dataHi * 1.25;
    if (!(lo > 0.0)) lo = std::min(hi, dataHi) / 10.0;
  } else {
    const double pad = 0.05 * std::max(dataHi - dataLo, std::abs(dataHi) * 1e-3 + 1e-12);
    if (!haveLo) lo = dataLo - pad;
    if (!haveHi) hi = dataHi + pad;
  }
  if (!(hi > lo)) hi = log ? lo * 10.0 : lo + 1.0;
  axis->SetBehavior(vtkAxis::FIXED);
  if (log)
    axis->SetUnscaledRange(lo, hi);
  else
    axis->SetRange(lo, hi);
}

}  // namespace

bool plottable(double x, bool log) { return std::isfinite(x) && (!log || x > 0.0); }

ChartFigure::ChartFigure(const PlotFrame& frame)
    : frame_(frame),
      fonts_(fontSizesFor(frame.width, frame.height)),
      scale_(std::clamp(std::min(frame.width / 1200.0, frame.height / 900.0), 0.55, 2.5)),
      chart_(vtkSmartPointer<vtkChartXY>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()),
      bounds_{kInf, -kInf, kInf, -kInf} {
  renderer_->SetBackground(1, 1, 1);
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(chart_);
  renderer_->AddActor(actor);
}

bool ChartFigure::addCurve(const Curve& curve, std::size_t index) {
  std::vector<double> x, y;
  const std::size_t n = std::min(curve.x.size(), curve.y.size());
  for (std::size_t i = 0; i < n; ++i)
    if (plottable(curve.x[i], frame_.logX) && plottable(curve.y[i], frame_.logY)) {
      x.push_back(curve.x[i]);
      y.push_back(curve.y[i]);
    }
  if (x.empty()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    bounds_[0] = std::min(bounds_[0], x[i]);
    bounds_[1] = std::max(bounds_[1], x[i]);
    bounds_[2] = std::min(bounds_[2], y[i]);
    bounds_[3] = std::max(bounds_[3], y[i]);
  }
  const int id = series_++;
  vtkNew<vtkTable> table;
  table->AddColumn(column("x" + std::to_string(id), x));
  table->AddColumn(column("y" + std::to_string(id), y));

  // A lone point cannot draw a line: show it as a marker.
  Marker marker = curve.marker;
  if (marker == Marker::None && (curve.line == LineStyle::None || x.size() == 1)) marker = Marker::Circle;
  vtkPlot* plot = chart_->AddPlot(curve.line == LineStyle::None ? vtkChart::POINTS : vtkChart::LINE);
  plot->SetInputData(table, 0, 1);
  const Rgb c = curve.colour.value_or(paletteColour(index));
  plot->SetColor(c.r, c.g, c.b, 255);
  plot->SetWidth(static_cast<float>(std::max(1.0, curve.lineWidth * scale_)));
  plot->GetPen()->SetLineType(penType(curve.line));
  if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
    points->SetMarkerStyle(markerStyle(marker));
    points->SetMarkerSize(static_cast<float>(std::max(6.0, 11.0 * scale_)));
  }
  plot->SetLabel(curve.label);
  plot->SetLegendVisibility(!curve.label.empty());
  plot->SetTooltipLabelFormat("");
  ++curves_;
  if (!curve.label.empty()) ++labelled_;
  return true;
}

bool ChartFigure::addArea(const std::vector<double>& x, const std::vector<double>& y, double base,
                          const Rgb& colour, double opacity) {
  std::vector<double> xs, lo, hi;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (plottable(x[i], frame_.logX) && std::isfinite(y[i])) {
      xs.push_back(x[i]);
      lo.push_back(base);
      hi.push_back(y[i]);
    }
  if (xs.size() < 2) return false;
  const int id = series_++;
  vtkNew<vtkTable> table;
  const std::string sx = "ax" + std::to_string(id), slo = "alo" + std::to_string(id),
                    shi = "ahi" + std::to_string(id);
  table->AddColumn(column(sx, xs));
  table->AddColumn(column(slo, lo));
  table->AddColumn(column(shi, hi));
  auto* area = vtkPlotArea::SafeDownCast(chart_->AddPlot(vtkChart::AREA));
  if (!area) return false;
  area->SetInputData(table);
  area->SetInputArray(0, sx);
  area->SetInputArray(1, slo);
  area->SetInputArray(2, shi);
  area->SetColor(colour.r, colour.g, colour.b, static_cast<unsigned char>(std::clamp(opacity, 0.0, 1.0) * 255));
  area->SetLegendVisibility(false);
  return true;
}

void ChartFigure::write(const std::filesystem::path& png, OffscreenContext* context) {
  chart_->SetTitle(frame_.title);
  setFont(chart_->GetTitleProperties(), fonts_.title, true);
  styleAxis(chart_->GetAxis(vtkAxis::BOTTOM), frame_.xLabel, frame_.logX, fonts_);
  styleAxis(chart_->GetAxis(vtkAxis::LEFT), frame_.yLabel, frame_.logY, fonts_);
  rangeAxis(chart_->GetAxis(vtkAxis::BOTTOM), frame_.xMin, frame_.xMax, bounds_[0], bounds_[1], frame_.logX);
  rangeAxis(chart_->GetAxis(vtkAxis::LEFT), frame_.yMin, frame_.yMax, bounds_[2], bounds_[3], frame_.logY);

  chart_->SetShowLegend(labelled_ > 1);
  if (vtkChartLegend* legend = chart_->GetLegend()) {
    const bool right = frame_.legend == LegendCorner::TopRight || frame_.legend == LegendCorner::BottomRight;
    const bool top = frame_.legend == LegendCorner::TopRight || frame_.legend == LegendCorner::TopLeft;
    legend->SetHorizontalAlignment(right ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT);
    legend->SetVerticalAlignment(top ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
    legend->SetLabelSize(fonts_.legend);
    setFont(legend->GetLabelProperties(), fonts_.legend);
    legend->SetSymbolWidth(static_cast<int>(60 * scale_));
    legend->GetBrush()->SetColor(255, 255, 255, 230);
  }

  vtkNew<vtkTextActor> note;
  if (curves_ == 0) {
    note->SetInput("no data");
    setFont(note->GetTextProperty(), fonts_.title);
    note->GetTextProperty()->SetColor(0.45, 0.45, 0.45);
    note->GetTextProperty()->SetJustificationToCentered();
    note->GetTextProperty()->SetVerticalJustificationToCentered();
    note->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    note->SetPosition(0.5, 0.5);
    renderer_->AddActor2D(note);
  }
  renderToPng(renderer_.GetPointer(), frame_.width, frame_.height, png, context);
  if (curves_ == 0) renderer_->RemoveActor2D(note);
}

}  // namespace silodem::render::detail
