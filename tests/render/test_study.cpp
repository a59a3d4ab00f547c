// renderStudy on small synthetic result folders: every figure type, the report, and odd inputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "silodem/render/colour.h"
#include "silodem/render/image_check.h"
#include "silodem/render/render_error.h"
#include "silodem/render/study_renderer.h"
#include "study_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {

bool has(const std::vector<fs::path>& files, const std::string& name) {
  return std::any_of(files.begin(), files.end(), [&](const fs::path& p) { return p.filename() == name; });
}

}  // namespace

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

TEST(Study, OtherSchemaVersionIsRefusedWithTheVersions) {
  TempDir dir("oldschema");
  nlohmann::json r = toJson(fixture::study(dir.path()));
  r["schema_version"] = 1;
  std::ofstream(dir.path() / "result.json") << r.dump();
  try {
    renderStudy(dir.path());
    FAIL() << "a version-1 result was rendered";
  } catch (const RenderError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("result.json"), std::string::npos) << what;
    EXPECT_NE(what.find("schema_version 1"), std::string::npos) << what;
    EXPECT_NE(what.find("version 2"), std::string::npos) << what;
  }
}

TEST(Study, MissingPieceIsNamed) {
  TempDir dir("missingpiece");
  nlohmann::json r = toJson(fixture::study(dir.path()));
  r["runs"][1]["series"].erase("height");
  std::ofstream(dir.path() / "result.json") << r.dump();
  try {
    renderStudy(dir.path());
    FAIL() << "a result without runs[1].series.height was rendered";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("runs[1].series.\"height\" is missing"), std::string::npos) << e.what();
  }
}

TEST(Study, OddResultRendersWhatItCanAndLogs) {
  TempDir dir("odd");
  silodem::studies::StudyResult r = fixture::study(dir.path());
  r.study = "downward-sweep";
  r.packings.clear();
  r.runs.resize(1);
  r.runReplica.resize(1);
  r.summaries.resize(1);
  silodem::studies::WallRunResult& run = r.runs[0];
  run.snapshots[0].particlesFile = "snapshots/missing.csv";
  run.snapshots[0].stress = {};
  run.snapshots[0].janssen = fixture::fit(false, 0, 0, 0, false);
  run.snapshots[1].stress.sigmaZZ.assign(run.snapshots[1].stress.z.size(), NAN);
  for (double& m : run.series.apparentMass) m = NAN;
  run.displacements[0].histogramCounts.assign(run.displacements[0].histogramCounts.size(), 0);
  for (auto& row : run.displacements[0].meanDz) row.assign(row.size(), NAN);
  r.summaries[0].finalL = NAN;
  summarize(r);
  fixture::write(dir.path(), r);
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

TEST(Study, ReversedJanssenIsShownOnlyWhereTheResultNamesItBest) {
  TempDir dir("reversed");
  silodem::studies::StudyResult r = fixture::study(dir.path());
  // Run 0: at the stop the reversed form is the best fit (a wall moved down); at the start not.
  auto reversed = [](double l, double rms) {
    silodem::studies::FitResult f = fixture::fit(true, l, 0, 20.6, false);
    f.model = "janssen-reversed";
    f.rmsResidual = rms;
    return f;
  };
  for (int k : {0, 1}) {
    silodem::studies::SnapshotResult& s = r.runs[0].snapshots[k];
    s.janssenReversed = reversed(k == 0 ? 31.0 : 7.25, k == 0 ? 5.0 : 0.05);
    s.bestFit = silodem::studies::bestFitModel(s.janssen, s.vanelClement, s.janssenReversed);
  }
  ASSERT_EQ(r.runs[0].snapshots[1].bestFit, "janssen-reversed");
  ASSERT_NE(r.runs[0].snapshots[0].bestFit, "janssen-reversed");
  fixture::write(dir.path(), r);
  RenderStudyOptions opt;
  opt.particles = false;
  renderStudy(dir.path(), opt);
  const std::string html = slurp(dir.path() / "report.html");
  EXPECT_NE(html.find("stop: reversed Janssen: l = 7.25 d"), std::string::npos);
  EXPECT_EQ(html.find("l = 31 d"), std::string::npos) << "a reversed fit that is not the best was shown";
}
