#include "silodem/render/output_index.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <sstream>
#include <system_error>

#include "report_html.h"
#include "silodem/render/render_error.h"
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/results/study_result.h"
#include "study_result.h"
#include "text_file.h"
#include "tradeoff_result.h"

namespace silodem::render {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string pm(const studies::ReplicaStat& s, const char* unit) {
  if (!std::isfinite(s.mean)) return "n/a";
  return studies::formatWithError(s.mean, s.sem, " \u00b1 ") + (*unit ? std::string(" ") + unit : "");
}

// The first figure of `names` the folder has: the overview a reader looks at first.
std::string thumbnail(const fs::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const std::string& n : names)
    if (fs::is_regular_file(dir / "figures" / n, ec)) return "figures/" + n;
  std::vector<std::string> any;
  for (const auto& e : fs::directory_iterator(dir / "figures", ec))
    if (e.path().extension() == ".png") any.push_back(e.path().filename().string());
  std::sort(any.begin(), any.end());
  return any.empty() ? "" : "figures/" + any.front();
}

void fromStudy(IndexEntry& e, const fs::path& dir, const json& j) {
  const studies::StudyResult r = detail::studyResultFrom(j, dir / "result.json");
  e.kind = r.study;
  // A run imported from another engine says so where the preset is named.
  e.preset = r.preset + (r.provenance.engine != "silodem" ? ", run by " + r.provenance.engine : "");
  e.date = detail::whenText(r.provenance.startTime);
  e.status = r.complete ? "complete" : "partial";
  const std::string k = r.replicas > 1 ? std::to_string(r.replicas) + " replicas" : "1 replica";
  if (!r.packings.empty())
    e.headlines.push_back("packing (" + k + "): saturation stress " + pm(r.initial.saturationStress, "mg/d^2") +
                          ", Vanel-Clement kappa " + pm(r.initial.vanelClementKappa, ""));
  for (const studies::SpeedSummary& s : r.speeds) {
    const studies::ReplicaStat& kappa = s[&studies::RunSummary::finalKappa];
    e.headlines.push_back("v_s = " + std::string(s.wallVelocity > 0 ? "+" : "") + studies::formatNumber(s.wallVelocity, 3) +
                          " d/tau, after relaxing: saturation stress " +
                          pm(s[&studies::RunSummary::finalSaturationStress], "mg/d^2") + ", apparent mass " +
                          pm(s[&studies::RunSummary::finalApparentMass], "") +
                          (kappa.count > 0 ? ", Janssen kappa " + pm(kappa, "") : ", no Janssen fit"));
  }
  // The downward wall's story is the apparent mass; the upward one's the saturation stress.
  if (r.study == "downward-sweep")
    e.thumbnail = thumbnail(dir, {"sweep-apparent-mass.png", "sweep-saturation-series.png", "packing-stress.png"});
  else
    e.thumbnail = thumbnail(dir, {"sweep-saturation-series.png", "sweep-apparent-mass.png", "packing-stress.png"});
}

void fromTradeoff(IndexEntry& e, const fs::path& dir, const json& j) {
  const studies::TradeoffResult t = detail::readTradeoffResult(j, dir / "result.json");
  e.kind = "tradeoff";
  e.preset = t.preset;
  e.date = detail::whenText(t.provenance.startTime);
  e.status = t.complete ? "complete" : "partial";
  std::size_t runs = 0;
  for (const studies::TradeoffRun& r : t.runs) runs += !r.duplicate();
  e.headlines.push_back(std::to_string(runs) + " settings run, " + std::to_string(t.recommendations.size()) +
                        " recommendations");
  if (!t.recommendations.empty()) e.headlines.push_back(t.recommendations.front());
  e.thumbnail = thumbnail(dir, {});
}

// compare.json names the results it compared; its own time is the file's.
void fromComparison(IndexEntry& e, const fs::path& dir, const json& j) {
  e.kind = "compare";
  e.preset = j.is_object() && j.contains("study") && j["study"].is_string() ? j["study"].get<std::string>() : "";
  e.status = "complete";
  std::string names;
  if (j.is_object() && j.contains("results") && j["results"].is_array())
    for (const json& n : j["results"])
      if (n.is_string()) names += (names.empty() ? "" : ", ") + detail::folderName(n.get<std::string>());
  e.headlines.push_back("compares " + (names.empty() ? std::string("(none named)") : names));
  std::size_t beyond = 0, all = 0;
  if (j.is_object() && j.contains("numbers") && j["numbers"].is_array())
    for (const json& n : j["numbers"]) {
      ++all;
      beyond += n.is_object() && n.value("beyond_two_sigma", false);
    }
  if (all > 0)
    e.headlines.push_back(std::to_string(beyond) + " of " + std::to_string(all) +
                          " headline numbers differ by more than two standard errors");
  e.thumbnail = thumbnail(dir, {"compare-kappa.png", "compare-apparent-mass.png"});
}

}  // namespace

std::vector<IndexEntry> indexEntries(const fs::path& folder) {
  std::vector<IndexEntry> out;
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(folder, ec)) {
    if (!d.is_directory(ec)) continue;
    const fs::path dir = d.path();
    const bool study = fs::is_regular_file(dir / "result.json", ec);
    const bool comparison = !study && fs::is_regular_file(dir / "compare.json", ec);
    if (!study && !comparison) continue;  // the packing cache, a bench folder, ...
    IndexEntry e;
    e.folder = dir.filename().string();
    try {
      const json j = detail::readResultJson(dir / (study ? "result.json" : "compare.json"));
      if (comparison) fromComparison(e, dir, j);
      else if (j.is_object() && j.value("study", std::string()) == "tradeoff") fromTradeoff(e, dir, j);
      else fromStudy(e, dir, j);
    } catch (const std::exception& ex) {
      // The reason without the machine's paths: the index is shared with the folder.
      e.status = "not readable: " + detail::withoutFolder(ex.what(), folder);
      e.readable = false;
      e.headlines.clear();
    }
    const char* page = comparison ? "compare.html" : "report.html";
    if (fs::is_regular_file(dir / page, ec)) e.page = e.folder + "/" + page;
    if (!e.thumbnail.empty()) e.thumbnail = e.folder + "/" + e.thumbnail;
    if (e.date.empty()) {
      // The time of the file, for a result that does not carry its own.
      const auto t = fs::last_write_time(dir / (study ? "result.json" : "compare.json"), ec);
      if (!ec) {
        const auto sys = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
            t - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
        const std::time_t tt = std::chrono::system_clock::to_time_t(sys);
        char buf[32];
        std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&tt));
        e.date = buf;
      }
    }
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const IndexEntry& a, const IndexEntry& b) {
    if (a.readable != b.readable) return a.readable;
    return a.date != b.date ? a.date > b.date : a.folder < b.folder;
  });
  return out;
}

fs::path writeOutputIndex(const fs::path& folder) {
  using detail::escapeHtml;
  const std::vector<IndexEntry> entries = indexEntries(folder);
  std::ostringstream o;
  const std::string name = detail::folderName(folder);
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>silodem runs in "
    << escapeHtml(name) << "</title>\n<style>" << detail::pageStyle() << "</style>\n</head>\n<body>\n"
    << "<h1>silodem runs in " << escapeHtml(name) << "</h1>\n<p class=\"subtitle\">" << entries.size()
    << (entries.size() == 1 ? " run" : " runs")
    << ", newest first. Values are the mean \u00b1 one standard error over the replicas. Each run's page has the "
       "rest.</p>\n";
  o << "<table class=\"runs\">\n<tr><th>run</th><th>study</th><th>started</th><th>headline numbers</th><th>figure</th></tr>\n";
  for (const IndexEntry& e : entries) {
    o << "<tr><td>";
    if (e.page.empty()) o << escapeHtml(e.folder) << "<br>(no page yet: silodem render " << escapeHtml(e.folder) << ")";
    else o << "<a href=\"" << escapeHtml(detail::urlPath(e.page)) << "\">" << escapeHtml(e.folder) << "</a>";
    o << "</td><td>" << escapeHtml(e.kind) << (e.preset.empty() ? "" : "<br>" + escapeHtml(e.preset))
      << "<br>" << escapeHtml(e.status) << "</td><td>" << escapeHtml(e.date) << "</td><td><ul>";
    for (const std::string& h : e.headlines) o << "<li>" << escapeHtml(h) << "</li>";
    o << "</ul></td><td>";
    if (!e.thumbnail.empty()) {
      const std::string target = e.page.empty() ? e.thumbnail : e.page;
      o << "<a href=\"" << escapeHtml(detail::urlPath(target)) << "\"><img src=\"" << escapeHtml(detail::urlPath(e.thumbnail))
        << "\" alt=\""
        << escapeHtml(e.folder) << "\"></a>";
    }
    o << "</td></tr>\n";
  }
  o << "</table>\n</body>\n</html>\n";
  const fs::path html = folder / "index.html";
  detail::writeTextAtomic(o.str(), html);
  return html;
}

}  // namespace silodem::render
