// Line plots, histograms and image maps from small synthetic data, checked by their pixels.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "silodem/render/histogram_figure.h"
#include "silodem/render/image_check.h"
#include "silodem/render/image_map_figure.h"
#include "silodem/render/line_plot_figure.h"
#include "silodem/render/offscreen_context.h"
#include "test_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Rgb kRed{220, 30, 30}, kBlue{30, 60, 220}, kGreen{20, 160, 40};

OffscreenContext& context() {
  static OffscreenContext ctx;  // one for the suite: shaders compile once
  return ctx;
}
}  // namespace

TEST(LinePlot, CurvesWithStylesAndLegend) {
  TempDir dir("lineplot");
  Curve data{"data", {}, {}, kRed, LineStyle::Solid, Marker::Circle};
  Curve fit{"Janssen fit", {}, {}, kBlue, LineStyle::Dotted};
  Curve fit2{"Vanel-Clement fit", {}, {}, kGreen, LineStyle::Dashed};
  for (int i = 0; i <= 40; ++i) {
    const double x = i * 2.5;
    data.x.push_back(x);
    data.y.push_back(30.0 * (1 - std::exp(-x / 25.0)) + ((i % 3) - 1) * 0.6);
    fit.x.push_back(x);
    fit.y.push_back(30.0 * (1 - std::exp(-x / 25.0)));
    fit2.x.push_back(x);
    fit2.y.push_back(x < 8 ? x : 8 + 22.0 * (1 - std::exp(-(x - 8) / 22.0)));
  }
  data.y[5] = kNaN;  // must be skipped, not crash
  PlotFrame frame;
  frame.title = "Vertical stress";
  frame.xLabel = "depth z0 - z (d)";
  frame.yLabel = "sigma_zz (mg/d^2)";
  frame.legend = LegendCorner::BottomRight;
  const fs::path png = dir.path() / "lines.png";
  renderLinePlot({data, fit, fit2}, frame, png, &context());
  const ImageStats s = inspectPng(png, {kRed, kBlue, kGreen}, 60.0);
  EXPECT_EQ(s.width, 1200);
  EXPECT_EQ(s.height, 900);
  EXPECT_FALSE(s.uniform);
  EXPECT_GT(s.backgroundFraction, 0.6);  // white paper, mostly
  for (double f : s.fractions) EXPECT_GT(f, 2e-4);
  // Solid line with markers has more ink than a dotted line.
  EXPECT_GT(s.fractions[0], s.fractions[1]);
}

TEST(LinePlot, LogAxisAndOddData) {
  TempDir dir("logplot");
  Curve c{"l", {1e-4, 1e-3, 1e-2, 0.0, -1.0, 1e-1}, {20, 25, 30, 99, 99, 40}, kRed, LineStyle::Solid,
          Marker::Square};
  Curve empty{"empty", {}, {}};
  Curve nan{"nan", {kNaN}, {kNaN}};
  PlotFrame frame;
  frame.title = "Janssen length";
  frame.xLabel = "|v_s| (d/tau)";
  frame.yLabel = "l (d)";
  frame.logX = true;
  frame.width = 800;
  frame.height = 600;
  const fs::path png = dir.path() / "log.png";
  renderLinePlot({c, empty, nan}, frame, png, &context());
  const ImageStats s = inspectPng(png, {kRed}, 60.0);
  EXPECT_EQ(s.width, 800);
  EXPECT_EQ(s.height, 600);
  EXPECT_GT(s.fractions[0], 5e-4);

  // Nothing plottable at all: a frame with a note, not a crash or a blank image.
  renderLinePlot({empty, nan}, frame, dir.path() / "none.png", &context());
  EXPECT_FALSE(inspectPng(dir.path() / "none.png").uniform);
}

TEST(Histogram, OverlaidSeries) {
  TempDir dir("hist");
  HistogramSeries a{"bulk", {}, {}, kRed, LineStyle::Solid};
  HistogramSeries b{"wall", {}, {}, kBlue, LineStyle::Dashed};
  HistogramSeries c{"wall top", {}, {}, kGreen, LineStyle::DashDot};
  for (int i = 0; i <= 20; ++i) {
    a.binEdges.push_back(i * 0.05);
    b.binEdges.push_back(i * 0.05);
    c.binEdges.push_back(i * 0.05);
  }
  for (int i = 0; i < 20; ++i) {
    const double z = (i + 0.5) * 0.05;
    a.counts.push_back(1000 * std::exp(-std::pow((z - 0.2) / 0.1, 2)));
    b.counts.push_back(80 * std::exp(-std::pow((z - 0.9) / 0.08, 2)));
    c.counts.push_back(30 * std::exp(-std::pow((z - 0.4) / 0.2, 2)));
  }
  c.counts[3] = kNaN;
  HistogramOptions opt;
  opt.frame.title = "Contact mobilisation";
  opt.frame.xLabel = "zeta = F_t / (mu F_n) (1)";
  opt.frame.yLabel = "fraction of contacts (1)";
  opt.normalise = true;
  const fs::path png = dir.path() / "zeta.png";
  renderHistogram({a, b, c}, opt, png, &context());
  const ImageStats s = inspectPng(png, {kRed, kBlue, kGreen}, 50.0);
  EXPECT_EQ(s.width, 1200);
  EXPECT_FALSE(s.uniform);
  for (double f : s.fractions) EXPECT_GT(f, 3e-4);
}

TEST(Histogram, SingleSeriesAndDegenerateInput) {
  TempDir dir("hist1");
  HistogramSeries dz{"movement", {-1, 0, 1, 2, 3, 4, 5, 6, 7}, {40, 900, 300, 80, 30, 12, 5, 2}, kBlue};
  HistogramSeries broken{"broken", {1, 1, kNaN}, {5, 5}};
  HistogramOptions opt;
  opt.frame.title = "delta z during wall movement";
  opt.frame.xLabel = "delta z (d)";
  opt.frame.yLabel = "particles (1)";
  const fs::path png = dir.path() / "dz.png";
  renderHistogram({dz, broken}, opt, png, &context());
  const ImageStats s = inspectPng(png, {kBlue}, 40.0);
  EXPECT_GT(s.fractions[0], 1e-3);
}

TEST(ImageMap, MeanDisplacementWithEmptyBins) {
  TempDir dir("map");
  GridMap map;
  for (int i = 0; i <= 10; ++i) map.xEdges.push_back(i * 1.0);
  for (int j = 0; j <= 22; ++j) map.yEdges.push_back(10.0 + j * 5.0);
  for (int j = 0; j < 22; ++j) {
    std::vector<double> row;
    for (int i = 0; i < 10; ++i) row.push_back(-0.5 + std::pow(i / 9.0, 4) * 6.0);
    map.values.push_back(row);
  }
  for (int j = 0; j < 22; ++j) map.values[j][0] = kNaN;  // an empty column at the axis
  ImageMapOptions opt;
  opt.frame.title = "mean delta z, wall movement";
  opt.frame.xLabel = "r (d)";
  opt.frame.yLabel = "z (d)";
  opt.colourBarLabel = "mean delta z (d)";
  const fs::path png = dir.path() / "map.png";
  renderImageMap(map, opt, png, &context());
  const ImageStats s = inspectPng(png, {kNeutralGrey, Rgb{178, 24, 43}}, 20.0);
  EXPECT_EQ(s.width, 1200);
  EXPECT_EQ(s.height, 900);
  // One column in ten is empty: a few percent of the image is neutral grey.
  EXPECT_GT(s.fractions[0], 0.01);
  EXPECT_LT(s.fractions[0], 0.15);
  EXPECT_GT(s.fractions[1], 0.005);  // the fast ring at the wall, dark red

  GridMap nothing;
  renderImageMap(nothing, opt, dir.path() / "empty.png", &context());
  EXPECT_FALSE(inspectPng(dir.path() / "empty.png").uniform);
}

TEST(LinePlot, ErrorBarsAndBandsAddInkWhereTheUncertaintyIs) {
  TempDir dir("errors");
  Curve plain{"mean", {1, 2, 3, 4}, {1.0, 1.5, 1.2, 1.4}, kRed, LineStyle::Solid, Marker::Circle};
  Curve bars = plain;
  bars.yErr = {0.3, kNaN, 0.4, 0.0};  // two bars: NaN and 0 mean none
  Curve band = plain;
  band.yErr = {0.3, 0.3, 0.4, 0.3};
  band.errorBand = true;
  PlotFrame frame;
  frame.title = "mean and standard error";
  const Rgb kPink{245, 196, 196};  // kRed at 22 % over white
  auto ink = [&](const Curve& c, const std::string& name) {
    const fs::path png = dir.path() / name;
    renderLinePlot({c}, frame, png, &context());
    return inspectPng(png, {kRed, kPink}, 30.0);
  };
  const ImageStats p = ink(plain, "plain.png"), b = ink(bars, "bars.png"), d = ink(band, "band.png");
  EXPECT_GT(b.fractions[0], p.fractions[0] * 1.02) << "the bars add red";
  EXPECT_LT(p.fractions[1], 1e-3);
  EXPECT_GT(d.fractions[1], 0.02) << "the band is a translucent fill";
}
