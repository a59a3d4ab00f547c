#pragma once
// Internal: dashed, dotted and dash-dot lines as polylines with gaps.

#include <array>
#include <vector>

#include "silodem/render/line_plot_figure.h"

namespace silodem::render::detail {

// Breaks a polyline into a dash pattern: NaN points separate the pieces, which vtkPlotLine
// draws as gaps. Lengths are in pixels of a plot area of `pixels` (x, y) spanning `range`
// (xlo, xhi, ylo, yhi; log axes measured in decades). Solid and None come back unchanged.
void dashCurve(const std::vector<double>& x, const std::vector<double>& y, LineStyle style,
               double lineWidth, const std::array<double, 4>& range, bool logX, bool logY,
               double pixelsX, double pixelsY, std::vector<double>& outX, std::vector<double>& outY);

}  // namespace silodem::render::detail
