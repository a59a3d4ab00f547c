// The cost-against-error figure: markers where the data put them, and the tradeoff study's
// figure and report from a synthetic result.json.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include "silodem/render/image_check.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/pareto_figure.h"
#include "silodem/render/render_error.h"
#include "silodem/render/study_renderer.h"
#include "test_fixture.h"
#include "tradeoff_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {

const Rgb kRed{220, 30, 30}, kBlue{30, 60, 220};
const Rgb kNoiseGrey{110, 110, 110};  // the dashed noise floor (pareto_figure.cpp)

// Pixels within `half` of a point of the figure.
PixelBox around(const std::array<double, 2>& p, int half) {
  const int x = static_cast<int>(std::lround(p[0])), y = static_cast<int>(std::lround(p[1]));
  return {x - half, y - half, x + half + 1, y + half + 1};
}

// The plot area of a panel, less a few pixels at the frame.
PixelBox inside(const ParetoPanelLayout& p) {
  return {int(p.left) + 4, int(p.bottom) + 4, int(p.right) - 4, int(p.top) - 4};
}

}  // namespace

TEST(ParetoFigure, MarkersLandOnTheirData) {
  TempDir dir("pareto");
  const std::vector<ParetoGroup> groups{{"A", kRed, Marker::Square}, {"B", kBlue, Marker::Circle}};
  ParetoPanel first;
  first.title = "first quantity";
  first.points = {{0, 1.0, 0.1}, {0, 10.0, 0.01, 0.004}, {0, 30.0, 0.0}, {1, 3.0, 0.5}};
  first.front = {{1.0, 0.1}, {10.0, 0.01}, {30.0, 0.0}};
  first.noiseFloor = 0.05;
  ParetoPanel second;
  second.title = "second quantity";
  second.points = {{1, 2.0, 0.2}, {1, 20.0, 0.02}, {0, std::nan(""), 0.3}, {7, 5.0, 0.1}};  // unusable: skipped
  ParetoFigureOptions o;
  o.title = "cost against error";
  const fs::path png = dir.path() / "pareto.png";
  const ParetoFigureInfo info = renderParetoFigure(groups, {first, second}, o, png);

  const ImageStats all = inspectPng(png);
  EXPECT_EQ(all.width, info.width);
  EXPECT_EQ(all.height, info.height);
  EXPECT_EQ(info.width, 3 * o.panelWidth);  // two panels and the legend: one row of three cells
  EXPECT_GT(info.height, o.panelHeight);    // and the title above
  ASSERT_EQ(info.panels.size(), 2u);
  EXPECT_EQ(info.panels[0].drawn, 4u);
  EXPECT_EQ(info.panels[1].drawn, 2u);
  EXPECT_FALSE(all.uniform);

  // A marker of each group where its data point is; the zero error on its line below the data.
  for (const auto& [panel, cost, error, colour] :
       std::vector<std::tuple<std::size_t, double, double, Rgb>>{
           {0, 1.0, 0.1, kRed}, {0, 10.0, 0.01, kRed}, {0, 3.0, 0.5, kBlue}, {1, 20.0, 0.02, kBlue}, {0, 30.0, 0.0, kRed}}) {
    const auto at = info.pixel(panel, cost, error);
    ASSERT_TRUE(std::isfinite(at[0]) && std::isfinite(at[1])) << cost << ", " << error;
    const ImageStats s = inspectPng(png, around(at, 3), {colour}, 40.0);
    EXPECT_GT(s.fractions[0], 0.6) << "panel " << panel << " at " << cost << ", " << error;
  }
  ASSERT_TRUE(std::isfinite(info.panels[0].zeroError));
  EXPECT_LT(info.panels[0].zeroError, 0.01 / 3.0);  // under the smallest error, between two decades
  EXPECT_GT(info.panels[0].zeroError, 0.001 * 3.0);
  EXPECT_GT(info.panels[0].zeroError, info.panels[0].errorMin);
  EXPECT_FALSE(std::isfinite(info.panels[1].zeroError));  // no zeros there

  // Empty space stays empty, and group A, absent from the second panel, does not show there.
  EXPECT_LT(inspectPng(png, around(info.pixel(0, 30.0, 0.5), 3), {kRed, kBlue}, 40.0).fractions[0], 0.01);
  EXPECT_LT(inspectPng(png, inside(info.panels[1]), {kRed}, 40.0).fractions[0], 1e-4);

  // The noise floor is a grey line across the first panel at its height, and only there.
  const ParetoPanelLayout& p0 = info.panels[0];
  auto strip = [&](double error) {
    const int y = static_cast<int>(std::lround(info.pixel(0, 1.0, error)[1]));
    return inspectPng(png, PixelBox{int(p0.left) + 2, y - 3, int(p0.right) - 2, y + 4}, {kNoiseGrey}, 30.0).fractions[0];
  };
  EXPECT_GT(strip(0.05), 0.1);
  EXPECT_LT(strip(0.03), 0.01);
}

TEST(Study, TradeoffRendersParetoFigureAndReport) {
  TempDir dir("tradeoff");
  tradeoff_fixture::write(dir.path());
  std::vector<std::string> log;
  RenderStudyOptions opt;
  opt.log = [&](const std::string& s) { log.push_back(s); };
  const auto files = renderStudy(dir.path(), opt);

  ASSERT_EQ(files.size(), 2u);  // the figure and the report: none of the sweep studies' figures
  EXPECT_EQ(files[0], dir.path() / "figures/tradeoff_pareto.png");
  EXPECT_EQ(files[1], dir.path() / "report.html");

  // Eight quantities and the legend: three rows of three cells.
  const ParetoFigureOptions defaults;
  const ImageStats fig = inspectPng(files[0], {paletteColour(0), paletteColour(1), paletteColour(2), paletteColour(5)});
  EXPECT_EQ(fig.width, 3 * defaults.panelWidth);
  EXPECT_GT(fig.height, 3 * defaults.panelHeight);
  EXPECT_LT(fig.height, 4 * defaults.panelHeight);
  EXPECT_GT(fig.backgroundFraction, 0.6);
  for (double f : fig.fractions) EXPECT_GT(f, 2e-4);  // dt, k_n, skin and wall speed markers

  const std::string html = slurp(files[1]);
  EXPECT_EQ(count(html, "<img"), 1u);
  EXPECT_NE(html.find("src=\"figures/tradeoff_pareto.png\""), std::string::npos);
  for (std::string r : tradeoff_fixture::recommendations()) {
    for (std::size_t at = r.find('<'); at != std::string::npos; at = r.find('<', at)) r.replace(at, 1, "&lt;");
    EXPECT_NE(html.find("<li>" + r + "</li>"), std::string::npos) << r;
  }
  // One row per run that ran or failed, none for the two that repeat the base run.
  const std::size_t runs = tradeoff_fixture::result().runs.size();
  EXPECT_EQ(count(html, "<tr><td"), runs - 2);
  EXPECT_EQ(html.find("dt_0.0001"), std::string::npos);
  EXPECT_NE(html.find("numerical failure: overlap 0.12 d"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">3580</td>"), std::string::npos);       // kn 2e3, max overlap 35.8: in %, whole
  EXPECT_NE(html.find("<td class=\"num\">0.26 \u00b1 8</td>"), std::string::npos);  // dt 5e-5, saturation stress
  EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& s) { return s.find("size_200") != std::string::npos; }));
}

TEST(Study, TradeoffWithNullsStillRenders) {
  TempDir dir("tradeoff-odd");
  silodem::studies::TradeoffResult r = tradeoff_fixture::result();
  r.pareto.clear();
  r.recommendations.clear();
  r.noiseFloor = {};
  for (auto& run : r.runs)
    if (!run.errors.empty()) run.errors["kappa"] = silodem::studies::kNoValue;  // null in the file
  r.runs[1].wallSeconds = silodem::studies::kNoValue;
  tradeoff_fixture::write(dir.path(), r);
  std::vector<fs::path> files;
  ASSERT_NO_THROW(files = renderStudy(dir.path()));
  ASSERT_EQ(files.size(), 2u);
  EXPECT_FALSE(inspectPng(files[0]).uniform);
  EXPECT_NE(slurp(files[1]).find("(the result makes none)"), std::string::npos);

  // No runs and no quantities: a report that says so, no crash.
  TempDir bare("tradeoff-bare");
  r.runs.clear();
  r.quantities.clear();
  tradeoff_fixture::write(bare.path(), r);
  std::vector<std::string> log;
  RenderStudyOptions opt;
  opt.log = [&](const std::string& s) { log.push_back(s); };
  ASSERT_NO_THROW(files = renderStudy(bare.path(), opt));
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].filename(), "report.html");
  EXPECT_FALSE(log.empty());
}

namespace {

// The message of the RenderError that rendering `result` in a fresh folder throws; nothing
// may be written first.
std::string refusal(const nlohmann::json& result, std::string* file = nullptr) {
  TempDir dir("tradeoff-refused");
  tradeoff_fixture::write(dir.path(), result);
  if (file) *file = (dir.path() / "result.json").string();
  try {
    renderStudy(dir.path());
  } catch (const RenderError& e) {
    EXPECT_FALSE(fs::exists(dir.path() / "report.html"));
    EXPECT_FALSE(fs::exists(dir.path() / "figures"));
    return e.what();
  }
  ADD_FAILURE() << "rendered";
  return "";
}

}  // namespace

TEST(Study, TradeoffOfAnotherSchemaVersionIsRefused) {
  nlohmann::json r = toJson(tradeoff_fixture::result());
  r["schema_version"] = 1;
  std::string file;
  const std::string why = refusal(r, &file);
  EXPECT_EQ(why.rfind(file + ": ", 0), 0u) << why;
  EXPECT_NE(why.find("schema_version 1 is not the version 2 this build reads"), std::string::npos) << why;
}

TEST(Study, TradeoffWithAPieceMissingIsRefusedNamingIt) {
  nlohmann::json r = toJson(tradeoff_fixture::result());
  r["runs"][2].erase("errors");
  std::string file;
  const std::string why = refusal(r, &file);
  EXPECT_EQ(why.rfind(file + ": runs[2]: ", 0), 0u) << why;
  EXPECT_NE(why.find("'errors'"), std::string::npos) << why;
  // Nothing but the study's name.
  EXPECT_NE(refusal({{"study", "tradeoff"}, {"runs", nullptr}}).find("it has no schema_version"), std::string::npos);
}
