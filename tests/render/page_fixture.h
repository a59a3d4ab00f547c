#pragma once
// An output folder as silodem leaves it, for the page tests: two sweep studies, a tradeoff and
// a comparison of the two sweeps, each rendered, and the folder's index.html.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "silodem/render/compare_renderer.h"
#include "silodem/render/output_index.h"
#include "silodem/render/study_renderer.h"
#include "silodem/studies/results/comparison.h"
#include "study_fixture.h"
#include "tradeoff_fixture.h"

namespace page_fixture {

struct Page {
  std::string file;  // relative to the root given to writeOutputFolder
  std::string name;  // short, for screenshots
};

// Writes <root>/silodem-out/... and returns its pages: the index, a study report, the tradeoff
// report and the comparison.
inline std::vector<Page> writeOutputFolder(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  using namespace silodem::render;
  const fs::path out = root / "silodem-out";
  const fs::path a = out / "upward-sweep-20240101-000000", b = out / "upward-sweep-20240101-000100";
  const fs::path t = out / "tradeoff-20240101-000200", cmp = out / "compare-20240101-000300";
  for (const fs::path& d : {a, b, t, cmp}) fs::create_directories(d);
  RenderStudyOptions opt;
  opt.linkIndex = true;
  opt.maxStripPanels = 3;
  fixture::writeStudy(a);
  fixture::writeStudy(b);
  tradeoff_fixture::write(t);
  for (const fs::path& d : {a, b, t}) renderStudy(d, opt);
  const std::vector<silodem::studies::StudyResult> results{fixture::study(a), fixture::study(b)};
  const silodem::studies::Comparison comparison =
      silodem::studies::compareResults({a.filename().string(), b.filename().string()}, results);
  std::ofstream(cmp / "compare.json") << toJson(comparison).dump(1);  // as `silodem compare` writes it first
  renderComparison(cmp, comparison, results);
  writeOutputIndex(out);
  return {{"silodem-out/index.html", "index"},
          {"silodem-out/" + a.filename().string() + "/report.html", "study-report"},
          {"silodem-out/" + t.filename().string() + "/report.html", "tradeoff-report"},
          {"silodem-out/" + cmp.filename().string() + "/compare.html", "compare"}};
}

}  // namespace page_fixture
