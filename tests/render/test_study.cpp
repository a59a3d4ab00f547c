// renderStudy on small synthetic result folders: every figure type, the report, and odd inputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "silodem/render/colour.h"
#include "silodem/render/image_check.h"
#include "silodem/render/render_error.h"
#include "silodem/render/stress_fits.h"
#include "silodem/render/study_renderer.h"
#include "study_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {

bool has(const std::vector<fs::path>& files, const std::string& name) {
  return std::any_of(files.begin(), files.end(), [&](const fs::path& p) { return p.filename() == name; });
}

}  // namespace

TEST(StressFits, JanssenAndVanelClement) {
  EXPECT_DOUBLE_EQ(janssenStress(0.0, 0.6, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(janssenStress(-3.0, 0.6, 10.0), 0.0);
  EXPECT_NEAR(janssenStress(10.0, 0.6, 10.0), 0.6 * 10.0 * (1 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(janssenStress(1e4, 0.6, 10.0), 6.0, 1e-9);  // saturates at rho g l
  EXPECT_TRUE(std::isnan(janssenStress(1.0, 0.6, 0.0)));
  // Hydrostatic above a, continuous at a, saturating at rho g (a + l).
  EXPECT_NEAR(vanelClementStress(2.0, 0.6, 10.0, 4.0), 1.2, 1e-12);
  EXPECT_NEAR(vanelClementStress(4.0 - 1e-9, 0.6, 10.0, 4.0), vanelClementStress(4.0 + 1e-9, 0.6, 10.0, 4.0), 1e-8);
  EXPECT_NEAR(vanelClementStress(1e4, 0.6, 10.0, 4.0), 0.6 * 14.0, 1e-9);
  EXPECT_NEAR(vanelClementStress(7.0, 0.6, 10.0, -1.0), janssenStress(7.0, 0.6, 10.0), 1e-12);
}

TEST(Study, SweepRendersEveryFigureAndReport) {
  TempDir dir("study");
  fixture::writeStudy(dir.path());
  std::vector<std::string> log;
  RenderStudyOptions opt;
  opt.log = [&](const std::string& s) { log.push_back(s); };
  const auto files = renderStudy(dir.path(), opt);

  for (const char* name :
       {"packing-particles-packing.png", "packing-stress.png", "packing-zeta.png",
        "run0-v_s_p1e-2-particles-start.png", "run0-v_s_p1e-2-particles-stop.png",
        "run0-v_s_p1e-2-particles-relaxed.png", "run0-v_s_p1e-2-strip.png", "run0-v_s_p1e-2-stress.png",
        "run0-v_s_p1e-2-apparent-mass.png", "run0-v_s_p1e-2-saturation-stress.png",
        "run0-v_s_p1e-2-kinetic-energy.png", "run0-v_s_p1e-2-dz-movement-hist.png",
        "run0-v_s_p1e-2-dz-movement-map.png", "run0-v_s_p1e-2-dz-relaxation-hist.png",
        "run0-v_s_p1e-2-dz-relaxation-map.png", "run0-v_s_p1e-2-zeta-start.png", "run0-v_s_p1e-2-zeta-stop.png",
        "run0-v_s_p1e-2-zeta-relaxed.png", "run1-v_s_p1e-3-stress.png", "sweep-l.png", "sweep-kappa.png",
        "sweep-saturation.png", "report.html"})
    EXPECT_TRUE(has(files, name)) << name;

  std::size_t pngs = 0;
  for (const fs::path& f : files) {
    ASSERT_TRUE(fs::is_regular_file(f)) << f;
    if (f.extension() != ".png") continue;
    ++pngs;
    const ImageStats s = inspectPng(f);
    EXPECT_FALSE(s.uniform) << f;
    EXPECT_LT(s.backgroundFraction, 0.995) << f;
    const std::string n = f.filename().string();
    if (n.find("particles") == std::string::npos && n.find("strip") == std::string::npos) {
      EXPECT_EQ(s.width, 1200) << f;
      EXPECT_EQ(s.height, 900) << f;
    }
  }
  EXPECT_GE(pngs, 30u);

  // The stress figure carries the data colours and the dotted / dashed fits.
  const ImageStats stress = inspectPng(dir.path() / "figures/run0-v_s_p1e-2-stress.png",
                                       {paletteColour(0), paletteColour(1), paletteColour(2)}, 40.0);
  for (double f : stress.fractions) EXPECT_GT(f, 5e-4);
  // The band shows in the particle render.
  const ImageStats parts = inspectPng(dir.path() / "figures/run0-v_s_p1e-2-particles-start.png",
                                      {particle_colours::kBands[0], particle_colours::kBase, particle_colours::kRest},
                                      40.0, ColourMatch::Shaded);
  for (double f : parts.fractions) EXPECT_GT(f, 0.005);

  const std::string html = slurp(dir.path() / "report.html");
  std::size_t imgs = 0;
  for (std::size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1)) ++imgs;
  EXPECT_EQ(imgs, pngs);
  EXPECT_NE(html.find("&lt;b&gt;escaped&lt;/b&gt; &amp; fine"), std::string::npos);  // config, escaped
  EXPECT_NE(html.find("v_s=+1e-3"), std::string::npos);                               // runs table
  EXPECT_NE(html.find("Janssen fit failed"), std::string::npos);                      // run 1, start
  EXPECT_EQ(html.find("src=\"/"), std::string::npos);                                 // relative paths only
}

TEST(Study, PourWithoutRunsAndWithoutParticles) {
  TempDir dir("pour");
  fixture::writeStudy(dir.path(), /*pour=*/true);
  RenderStudyOptions opt;
  opt.particles = false;
  const auto files = renderStudy(dir.path(), opt);
  EXPECT_TRUE(has(files, "packing-stress.png"));
  EXPECT_TRUE(has(files, "packing-zeta.png"));
  EXPECT_TRUE(has(files, "report.html"));
  EXPECT_FALSE(has(files, "sweep-l.png"));
  EXPECT_FALSE(has(files, "packing-particles-packing.png"));
}

TEST(Study, MissingResultThrows) {
  TempDir dir("noresult");
  EXPECT_THROW(renderStudy(dir.path()), RenderError);
  std::ofstream(dir.path() / "result.json") << "{ not json";
  EXPECT_THROW(renderStudy(dir.path()), RenderError);
}

TEST(Study, OddResultRendersWhatItCanAndLogs) {
  TempDir dir("odd");
  nlohmann::json r = {
      {"schema_version", 1},
      {"study", "downward-sweep"},
      {"runs",
       {{{"label", "v_s=-1e-2"},
         {"wall_velocity", {{"value", -1e-2}, {"unit", "d/tau"}}},
         {"snapshots",
          {{{"label", "start"}, {"particles_file", "snapshots/missing.csv"},
            {"stress_profile", {{"z", {{"values", nlohmann::json::array()}}}, {"sigma_zz", nlohmann::json::array()}}},
            {"janssen", {{"ok", false}, {"reason", "too few points"}}}},
           {{"label", "stop"}, {"stress_profile", {{"z", {1.0, 2.0, nullptr}}, {"sigma_zz", {3.0, nullptr, 1.0}}}},
            {"height", 5.0}}}},
         {"series", {{"time", {0.0, 1.0}}, {"apparent_mass", {nullptr, nullptr}}}},
         {"displacements", {{{"label", "movement"}, {"histogram", {{"bin_edges", {0.0}}, {"counts", {}}}},
                             {"map", {{"r_edges", {0, 1}}, {"z_edges", {0, 1}}, {"mean_dz", {{nullptr}}}}}}}}}}},
      {"summary", {{"runs", {{{"wall_velocity", -1e-2}, {"final_l", nullptr}}}}}}};
  std::ofstream(dir.path() / "result.json") << r.dump();
  std::vector<std::string> log;
  RenderStudyOptions opt;
  opt.log = [&](const std::string& s) { log.push_back(s); };
  std::vector<fs::path> files;
  ASSERT_NO_THROW(files = renderStudy(dir.path(), opt));
  EXPECT_TRUE(has(files, "report.html"));
  EXPECT_FALSE(log.empty());
  for (const fs::path& f : files)
    if (f.extension() == ".png") EXPECT_FALSE(inspectPng(f).uniform) << f;
}

TEST(StressFits, ReversedJanssenGrowsFromHydrostatic) {
  EXPECT_DOUBLE_EQ(reversedJanssenStress(-1.0, 0.6, 6.0), 0.0);
  EXPECT_NEAR(reversedJanssenStress(12.0, 0.6, 6.0), 0.6 * 6.0 * std::expm1(2.0), 1e-12);
  EXPECT_NEAR(reversedJanssenStress(1e-6, 0.6, 6.0), 0.6e-6, 1e-12);  // hydrostatic at the top
  EXPECT_TRUE(std::isnan(reversedJanssenStress(1.0, 0.6, -2.0)));
}

TEST(Study, ReversedJanssenIsShownOnlyWhereItBeatsJanssen) {
  TempDir dir("reversed");
  fixture::writeStudy(dir.path());
  const fs::path resultFile = dir.path() / "result.json";
  nlohmann::json r = nlohmann::json::parse(slurp(resultFile));
  // Run 0: at the stop the reversed form fits better (a wall moved down); at the start worse.
  auto reversed = [](double l, double rms) {
    return nlohmann::json{{"ok", true}, {"model", "janssen-reversed"}, {"l", {{"value", l}, {"unit", "d"}}},
                          {"kappa", {{"value", 5.0 / l}, {"unit", "1"}}}, {"rms_residual", {{"value", rms}, {"unit", "mg/d^2"}}},
                          {"z0", {{"value", 20.6}, {"unit", "d"}}}, {"rho", {{"value", 0.6}, {"unit", "m/d^3"}}}};
  };
  r["runs"][0]["snapshots"][0]["janssen_reversed"] = reversed(31.0, 5.0);
  r["runs"][0]["snapshots"][1]["janssen_reversed"] = reversed(7.25, 0.05);
  std::ofstream(resultFile) << r.dump();
  RenderStudyOptions opt;
  opt.particles = false;
  renderStudy(dir.path(), opt);
  const std::string html = slurp(dir.path() / "report.html");
  EXPECT_NE(html.find("stop: reversed Janssen: l = 7.25 d"), std::string::npos);
  EXPECT_EQ(html.find("l = 31 d"), std::string::npos) << "a worse reversed fit was shown";
}
