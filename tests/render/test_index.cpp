// The output folder's index.html and the report's structure for people: contents, fit lines
// with their errors, provenance without the machine's paths.

#include <gtest/gtest.h>

#include <fstream>

#include <cctype>
#include <set>

#include "page_fixture.h"
#include "silodem/render/output_index.h"
#include "silodem/render/study_renderer.h"
#include "study_fixture.h"
#include "tradeoff_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

TEST(Index, ListsEveryRunNewestFirstAndNamesTheUnreadable) {
  TempDir dir("index");
  const fs::path older = dir.path() / "upward-sweep-1", newer = dir.path() / "pour-2", broken = dir.path() / "broken",
                 tradeoff = dir.path() / "tradeoff-3";
  for (const fs::path& d : {older, newer, broken, tradeoff, dir.path() / "packings"}) fs::create_directories(d);
  fixture::writeStudy(older);
  silodem::studies::StudyResult pour = fixture::study(newer, /*pour=*/true);
  pour.provenance.startTime = "2024-02-01T00:00:00Z";  // newer than the sweep's 2024-01-01
  fixture::write(newer, pour);
  std::ofstream(broken / "result.json") << "{\"study\": \"upward-sweep\", ";
  silodem::studies::TradeoffResult t = tradeoff_fixture::result();
  t.provenance.startTime = "2023-12-01T00:00:00Z";
  tradeoff_fixture::write(tradeoff, t);
  RenderStudyOptions opt;
  opt.particles = false;
  renderStudy(older, opt);  // the pour and the tradeoff have no page yet

  const std::vector<IndexEntry> e = indexEntries(dir.path());
  ASSERT_EQ(e.size(), 4u);  // not the packing cache
  EXPECT_EQ(e[0].folder, "pour-2");
  EXPECT_EQ(e[1].folder, "upward-sweep-1");
  EXPECT_EQ(e[2].folder, "tradeoff-3");
  EXPECT_EQ(e[3].folder, "broken");  // the unreadable last
  EXPECT_EQ(e[0].date, "2024-02-01 00:00:00 UTC");
  EXPECT_EQ(e[0].page, "");
  const auto find = [&](const std::string& name) {
    for (const IndexEntry& x : e)
      if (x.folder == name) return x;
    return IndexEntry{};
  };
  const IndexEntry sweep = find("upward-sweep-1");
  EXPECT_EQ(sweep.kind, "upward-sweep");
  EXPECT_EQ(sweep.status, "complete");
  EXPECT_EQ(sweep.page, "upward-sweep-1/report.html");
  EXPECT_EQ(sweep.thumbnail.rfind("upward-sweep-1/figures/", 0), 0u) << sweep.thumbnail;
  EXPECT_TRUE(fs::is_regular_file(dir.path() / sweep.thumbnail));
  ASSERT_EQ(sweep.headlines.size(), 3u);  // the packing and two wall speeds
  EXPECT_NE(sweep.headlines[1].find("v_s = +0.01 d/tau"), std::string::npos) << sweep.headlines[1];
  EXPECT_EQ(find("broken").status.rfind("not readable: ", 0), 0u) << find("broken").status;
  EXPECT_EQ(find("tradeoff-3").kind, "tradeoff");

  const fs::path html = writeOutputIndex(dir.path());
  const std::string page = slurp(html);
  EXPECT_NE(page.find("<a href=\"upward-sweep-1/report.html\">"), std::string::npos);
  EXPECT_NE(page.find("silodem render pour-2"), std::string::npos);  // how to make the missing page
  EXPECT_EQ(page.find(dir.path().string()), std::string::npos);     // no absolute paths
  EXPECT_LT(page.find("pour-2"), page.find("upward-sweep-1"));       // newest first
}

TEST(Report, ContentsFitLinesAndNoMachinePaths) {
  TempDir dir("report-structure");
  const fs::path run = dir.path() / "upward-sweep-1";
  fs::create_directories(run);
  fixture::writeStudy(run);
  RenderStudyOptions opt;
  opt.particles = false;
  opt.linkIndex = true;
  renderStudy(run, opt);
  const std::string html = slurp(run / "report.html");
  EXPECT_NE(html.find("<nav class=\"toc\">"), std::string::npos);
  // Every heading is in the contents, and every entry of the contents has its heading.
  std::size_t headings = 0;
  for (std::size_t at = html.find("<h2 id=\"sec-"); at != std::string::npos; at = html.find("<h2 id=\"sec-", at + 1)) {
    ++headings;
    const std::string id = html.substr(at + 8, html.find('"', at + 8) - at - 8);
    EXPECT_NE(html.find("<a href=\"#" + id + "\">"), std::string::npos) << id;
  }
  EXPECT_GE(headings, 8u);
  // The fixture's packing fit: l = 12 d with its error, its slabs and rms.
  EXPECT_NE(html.find("l = 12"), std::string::npos);
  EXPECT_NE(html.find(" slabs, rms "), std::string::npos);
  EXPECT_NE(html.find("\u00b1"), std::string::npos);
  EXPECT_NE(html.find("<th>wall time</th><td>1 min 0 s</td>"), std::string::npos) << html.substr(0, 3000);
  EXPECT_NE(html.find("1.5e6 particle-steps/s"), std::string::npos);
  EXPECT_NE(html.find("href=\"../index.html\""), std::string::npos);
  EXPECT_NE(html.find("href=\"result.json\""), std::string::npos);
  EXPECT_NE(html.find("@media print"), std::string::npos);
  EXPECT_EQ(html.find(dir.path().string()), std::string::npos);
  EXPECT_EQ(html.find("build_type"), std::string::npos);  // provenance for people, not JSON keys
}

namespace {

// Empty when every element of the page nests and closes (void elements excepted), every
// attribute is quoted and every id is unique; else what is wrong and where. Debian has no HTML5
// validator without Java; this catches what a generator gets wrong: a tag left open, one
// closed out of order, a duplicate anchor.
std::string structureErrors(const std::string& html) {
  static const std::set<std::string> kVoid{"meta", "img", "br", "hr", "link", "input", "source"};
  std::vector<std::string> open;
  std::set<std::string> ids;
  for (std::size_t at = html.find('<'); at != std::string::npos; at = html.find('<', at + 1)) {
    if (html.compare(at, 2, "<!") == 0) continue;  // the doctype
    const bool closing = html[at + 1] == '/';
    std::size_t p = at + (closing ? 2 : 1);
    std::string name;
    while (p < html.size() && std::isalnum(static_cast<unsigned char>(html[p]))) name += html[p++];
    const std::size_t end = html.find('>', p);
    if (name.empty() || end == std::string::npos) return "a '<' that starts no tag at " + std::to_string(at);
    const std::string attributes = html.substr(p, end - p);
    for (std::size_t q = attributes.find('='); q != std::string::npos; q = attributes.find('=', q + 1)) {
      if (q + 1 >= attributes.size() || attributes[q + 1] != '"') return "an unquoted attribute in <" + name + ">";
      q = attributes.find('"', q + 2);  // skip the value
      if (q == std::string::npos) return "an unclosed attribute value in <" + name + ">";
    }
    if (const std::size_t id = attributes.find(" id=\""); id != std::string::npos) {
      const std::string value = attributes.substr(id + 5, attributes.find('"', id + 5) - id - 5);
      if (!ids.insert(value).second) return "the id " + value + " twice";
    }
    if (closing) {
      if (open.empty() || open.back() != name)
        return "</" + name + "> closes " + (open.empty() ? std::string("nothing") : "<" + open.back() + ">");
      open.pop_back();
    } else if (!kVoid.count(name)) {
      open.push_back(name);
    }
    at = end;
  }
  return open.empty() ? "" : "<" + open.back() + "> is never closed";
}

}  // namespace

TEST(Pages, EveryPageIsWellFormed) {
  TempDir dir("pages");
  for (const page_fixture::Page& p : page_fixture::writeOutputFolder(dir.path())) {
    const std::string html = slurp(dir.path() / p.file);
    ASSERT_FALSE(html.empty()) << p.file;
    EXPECT_EQ(structureErrors(html), "") << p.file;
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u) << p.file;
    EXPECT_NE(html.find("<html lang=\"en\">"), std::string::npos) << p.file;
    EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos) << p.file;
  }
  // The checker itself finds what it is for.
  EXPECT_NE(structureErrors("<html><body><p>open</body></html>"), "");
  EXPECT_NE(structureErrors("<html><h2 id=\"a\"></h2><h2 id=\"a\"></h2></html>"), "");
  EXPECT_NE(structureErrors("<html><td class=num></td></html>"), "");
  EXPECT_EQ(structureErrors("<!DOCTYPE html><html><img src=\"x\" alt=\"y\"><br></html>"), "");
}
