#include "silodem/render/image_map_figure.h"

#include <vtkAxis.h>
#include <vtkChartHistogram2D.h>
#include <vtkColorLegend.h>
#include <vtkColorTransferFunction.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

#include "chart_figure.h"
#include "silodem/render/colour.h"
#include "silodem/render/png_output.h"
#include "text_style.h"

namespace silodem::render {

namespace {

// vtkColorLegend keeps its axis protected, and with it the font of the colour-bar labels. A
// pointer to member taken in a derived class is the standard-conforming way to reach it.
struct LegendAxis : vtkColorLegend {
  static vtkAxis* of(vtkColorLegend* legend) { return (legend->*(&LegendAxis::Axis)).GetPointer(); }
};

bool uniformEdges(const std::vector<double>& e) {
  if (e.size() < 2) return false;
  for (std::size_t i = 0; i + 1 < e.size(); ++i)
    if (!std::isfinite(e[i]) || !std::isfinite(e[i + 1]) || !(e[i + 1] > e[i])) return false;
  return true;
}

void addViridis(vtkColorTransferFunction* f, double lo, double hi) {
  static constexpr double kStops[][3] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458},
                                         {0.254, 0.265, 0.530}, {0.207, 0.372, 0.553},
                                         {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                                         {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441},
                                         {0.478, 0.821, 0.318}, {0.741, 0.873, 0.150},
                                         {0.993, 0.906, 0.144}};
  constexpr int n = sizeof(kStops) / sizeof(kStops[0]);
  for (int i = 0; i < n; ++i)
    f->AddRGBPoint(lo + (hi - lo) * i / (n - 1), kStops[i][0], kStops[i][1], kStops[i][2]);
}

void addDiverging(vtkColorTransferFunction* f, double limit) {
  // ColorBrewer RdBu, blue for negative (settling), red for positive (carried up).
  f->AddRGBPoint(-limit, 0.129, 0.400, 0.675);
  f->AddRGBPoint(-0.5 * limit, 0.573, 0.773, 0.871);
  f->AddRGBPoint(0.0, 0.969, 0.969, 0.969);
  f->AddRGBPoint(0.5 * limit, 0.957, 0.647, 0.510);
  f->AddRGBPoint(limit, 0.698, 0.094, 0.169);
}

}  // namespace

void renderImageMap(const GridMap& map, const ImageMapOptions& options,
                    const std::filesystem::path& png, OffscreenContext* context) {
  const PlotFrame frame = detail::supersampled(options.frame);
  const std::size_t nx = map.xEdges.size() > 1 ? map.xEdges.size() - 1 : 0;
  const std::size_t ny = std::min(map.yEdges.size() > 1 ? map.yEdges.size() - 1 : 0, map.values.size());
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < std::min(nx, map.values[j].size()); ++i)
      if (std::isfinite(map.values[j][i])) {
        lo = std::min(lo, map.values[j][i]);
        hi = std::max(hi, map.values[j][i]);
      }
  if (nx == 0 || ny == 0 || !(lo <= hi) || !uniformEdges(map.xEdges) || !uniformEdges(map.yEdges)) {
    detail::ChartFigure empty(options.frame);  // axes, title and a "no data" note
    empty.write(png, context);
    return;
  }

  MapColours scheme = options.colours;
  if (scheme == MapColours::Auto) scheme = (lo < 0.0 && hi > 0.0) ? MapColours::Diverging : MapColours::Sequential;
  double cLo = lo, cHi = hi;
  if (scheme == MapColours::Diverging) {
    const double m = std::max({std::abs(lo), std::abs(hi), 1e-12});
    cLo = -m;
    cHi = m;
  } else if (!(cHi > cLo)) {  // a single value: give the bar some width
    const double pad = std::max(std::abs(cLo) * 0.05, 1e-6);
    cLo -= pad;
    cHi += pad;
  }

  // Empty bins become a value below the colour range, drawn in the below-range colour: this
  // does not depend on how the histogram item treats NaN.
  const double empty = cLo - (cHi - cLo);
  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(nx), static_cast<int>(ny), 1);
  image->SetOrigin(map.xEdges.front(), map.yEdges.front(), 0.0);
  image->SetSpacing((map.xEdges.back() - map.xEdges.front()) / nx,
                    (map.yEdges.back() - map.yEdges.front()) / ny, 1.0);
  image->AllocateScalars(VTK_DOUBLE, 1);
  auto* px = static_cast<double*>(image->GetScalarPointer(0, 0, 0));
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double v = i < map.values[j].size() ? map.values[j][i] : NAN;
      px[j * nx + i] = std::isfinite(v) ? v : empty;
    }

  vtkNew<vtkColorTransferFunction> colours;
  if (scheme == MapColours::Diverging)
    addDiverging(colours, cHi);
  else
    addViridis(colours, cLo, cHi);
  const auto grey = kNeutralGrey.unit();
  colours->SetUseBelowRangeColor(true);
  colours->SetBelowRangeColor(grey[0], grey[1], grey[2]);
  colours->SetNanColor(grey[0], grey[1], grey[2]);
  colours->Build();

  const detail::FontSizes fonts = detail::fontSizesFor(frame.width, frame.height);
  vtkNew<vtkChartHistogram2D> chart;
  chart->SetInputData(image);
  chart->SetTransferFunction(colours);
  detail::placeChart(chart, frame.width, frame.height);
  chart->SetTitle(frame.title);
  detail::setFont(chart->GetTitleProperties(), fonts.title, true);
  struct AxisSpec {
    int which;
    const std::string& title;
    double lo, hi;
  };
  for (const AxisSpec& a : {AxisSpec{vtkAxis::BOTTOM, frame.xLabel, map.xEdges.front(), map.xEdges.back()},
                            AxisSpec{vtkAxis::LEFT, frame.yLabel, map.yEdges.front(), map.yEdges.back()}}) {
    vtkAxis* axis = chart->GetAxis(a.which);
    axis->SetTitle(a.title);
    detail::setFont(axis->GetTitleProperties(), fonts.axisTitle, true);
    detail::setFont(axis->GetLabelProperties(), fonts.axisLabels);
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(a.lo, a.hi);
    axis->SetGridVisible(false);
    const bool horizontal = a.which == vtkAxis::BOTTOM;
    detail::niceTicks(axis, a.lo, a.hi, horizontal ? 0.75 * frame.width : 0.78 * frame.height, fonts.axisLabels,
                      horizontal);
  }
  if (auto* legend = vtkColorLegend::SafeDownCast(chart->GetLegend())) {
    legend->SetTitle(options.colourBarLabel);
    detail::setFont(legend->GetLabelProperties(), fonts.axisTitle, true);  // the bar's title
    if (vtkAxis* axis = LegendAxis::of(legend)) {
      detail::setFont(axis->GetLabelProperties(), fonts.axisLabels);
      detail::setFont(axis->GetTitleProperties(), fonts.axisTitle, true);
      detail::niceTicks(axis, cLo, cHi, 0.78 * frame.height, fonts.axisLabels, false);
    }
  }

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  vtkNew<vtkContextActor> actor;
  actor->GetScene()->AddItem(chart);
  renderer->AddActor(actor);
  renderToPng(renderer.GetPointer(), options.frame.width, options.frame.height, png, context,
              detail::kChartSupersample);
}

}  // namespace silodem::render
