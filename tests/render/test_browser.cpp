// The pages in a real browser: headless Chromium opens the output folder's index, the study
// and tradeoff reports and a comparison page, each inside a harness page that checks, once it
// has loaded, that every image decodes to a non-zero size, that every link resolves (files in
// the folder, and #anchors on the page), and that nothing points outside the folder or to the
// network. Script errors are read from Chromium's console log. A screenshot of the top of
// each page is left in browser-check/screenshots/ beside the test binary, for a person to look
// at. Without Chromium the test says so and is skipped.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "page_fixture.h"
#include "silodem/render/image_check.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {

// SILODEM_CHROMIUM, else the first of the usual names on PATH; empty when none.
std::string findChromium() {
  if (const char* c = std::getenv("SILODEM_CHROMIUM"); c && *c) return c;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string probe = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return name;
  }
  return "";
}

// The checks, run by the harness page on the page in its iframe once both have loaded. The
// verdict is written into <pre id="verdict">, which --dump-dom prints.
constexpr const char* kHarnessScript = R"(
const verdict = document.getElementById('verdict');
const frame = document.getElementById('page');
function image(src) {
  return new Promise(done => { const i = new Image();
    i.onload = () => done({src, ok: i.naturalWidth > 0 && i.naturalHeight > 0, w: i.naturalWidth, h: i.naturalHeight});
    i.onerror = () => done({src, ok: false, w: 0, h: 0}); i.src = src; });
}
function file(url) {
  return new Promise(done => { const x = new XMLHttpRequest();
    x.onload = () => done({url, ok: (x.status === 200 || x.status === 0) && x.responseText.length > 0});
    x.onerror = () => done({url, ok: false}); x.open('GET', url); x.send(); });
}
frame.onload = async () => {
  const d = frame.contentDocument;
  if (!d) { verdict.textContent = JSON.stringify({error: 'the page cannot be read'}); return; }
  const outside = [];
  for (const e of d.querySelectorAll('[src], [href]')) {
    const v = e.getAttribute('src') || e.getAttribute('href');
    if (/^([a-z]+:|\/)/i.test(v)) outside.push(v);
  }
  const images = await Promise.all([...d.images].map(i => image(i.src)));
  const links = [], anchors = [];
  for (const a of d.querySelectorAll('a[href]')) {
    const h = a.getAttribute('href');
    if (h.startsWith('#')) anchors.push({href: h, ok: d.getElementById(h.slice(1)) !== null});
    else links.push(file(a.href));
  }
  verdict.textContent = JSON.stringify({images, links: await Promise.all(links), anchors, outside,
                                        scripts: d.scripts.length, title: d.title});
};
)";

struct PageCheck {
  std::string verdict;  // the harness's JSON, or empty
  std::string console;  // Chromium's log
};

std::string unescapeHtml(std::string s) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""},
                                 {"&amp;", "&"}})
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  return s;
}

std::string run(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

std::string chromiumFlags(const std::string& chromium, const fs::path& profile) {
  // --no-sandbox: CI runs as root, where Chromium's sandbox refuses to start.
  return "timeout 120 " + chromium + " --headless --no-sandbox --disable-gpu --no-first-run --hide-scrollbars" +
         " --user-data-dir='" + profile.string() + "'";
}

PageCheck check(const std::string& chromium, const fs::path& root, const std::string& page, int n) {
  const fs::path harness = root / ("harness-" + std::to_string(n) + ".html");
  std::ofstream(harness) << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"></head><body><pre id=\"verdict\">"
                         << "</pre><iframe id=\"page\" src=\"" << page << "\" width=\"1280\" height=\"900\"></iframe>"
                         << "<script>" << kHarnessScript << "</script></body></html>";
  const fs::path log = root / ("console-" + std::to_string(n) + ".txt");
  PageCheck c;
  const std::string dom = run(chromiumFlags(chromium, root / "profile") +
                              " --allow-file-access-from-files --enable-logging=stderr --v=0"
                              " --virtual-time-budget=20000 --dump-dom 'file://" +
                              harness.string() + "' 2>'" + log.string() + "'");
  std::smatch match;
  if (std::regex_search(dom, match, std::regex("<pre id=\"verdict\">([^<]*)</pre>"))) c.verdict = unescapeHtml(match[1]);
  c.console = slurp(log);
  return c;
}

}  // namespace

TEST(Browser, EveryPageLoadsItsImagesAndLinksInChromium) {
  const std::string chromium = findChromium();
  if (chromium.empty()) GTEST_SKIP() << "Chromium not found (install Debian's chromium, or set SILODEM_CHROMIUM): "
                                        "the pages were not checked in a browser";

  const fs::path root = fs::absolute("browser-check");
  fs::remove_all(root);
  const std::vector<page_fixture::Page> pages = page_fixture::writeOutputFolder(root);
  const fs::path shots = root / "screenshots";
  fs::create_directories(shots);
  int n = 0;
  for (const page_fixture::Page& p : pages) {
    const std::string& page = p.file;
    const std::string& name = p.name;
    SCOPED_TRACE(page);
    ASSERT_TRUE(fs::is_regular_file(root / page));
    const PageCheck c = check(chromium, root, page, ++n);
    ASSERT_FALSE(c.verdict.empty()) << "Chromium gave no verdict; its log:\n" << c.console;
    const nlohmann::json v = nlohmann::json::parse(c.verdict);
    ASSERT_FALSE(v.contains("error")) << v.dump();
    EXPECT_GT(v["images"].size(), 0u);
    for (const auto& i : v["images"]) EXPECT_TRUE(i["ok"].get<bool>()) << "image does not load: " << i.dump();
    for (const auto& l : v["links"]) EXPECT_TRUE(l["ok"].get<bool>()) << "link does not resolve: " << l.dump();
    for (const auto& l : v["anchors"]) EXPECT_TRUE(l["ok"].get<bool>()) << "anchor has no target: " << l.dump();
    EXPECT_TRUE(v["outside"].empty()) << "absolute or network references: " << v["outside"].dump();
    EXPECT_EQ(v["scripts"].get<int>(), 0);
    EXPECT_EQ(count(c.console, "Uncaught"), 0u) << c.console;
    EXPECT_EQ(count(c.console, "Not allowed to load"), 0u) << c.console;

    // The top of the page, for review.
    const fs::path png = shots / (name + ".png");
    run(chromiumFlags(chromium, root / "profile") + " --window-size=1280,1600 --screenshot='" + png.string() +
        "' 'file://" + (root / page).string() + "' >/dev/null 2>&1");
    ASSERT_TRUE(fs::is_regular_file(png));
    const ImageStats s = inspectPng(png);
    EXPECT_FALSE(s.uniform);
    EXPECT_EQ(s.width, 1280);
    std::printf("screenshot: %s\n", png.string().c_str());
  }
}
