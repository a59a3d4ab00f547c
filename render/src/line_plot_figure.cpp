#include "silodem/render/line_plot_figure.h"

#include "chart_figure.h"

namespace silodem::render {

void renderLinePlot(const std::vector<Curve>& curves, const PlotFrame& frame,
                    const std::filesystem::path& png, OffscreenContext* context) {
  detail::ChartFigure figure(frame);
  for (std::size_t i = 0; i < curves.size(); ++i) figure.addCurve(curves[i], i);
  figure.write(png, context);
}

}  // namespace silodem::render
