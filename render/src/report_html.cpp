#include "report_html.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <system_error>

#include "silodem/render/render_error.h"

namespace silodem::render::detail {

std::string escapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 2em auto; max-width: 1300px;
       color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { font-size: 1.3em; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: right; }
th { background: #f2f2f2; } td:first-child, th:first-child { text-align: left; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.95em; color: #444; max-width: 1200px; }
pre { background: #f7f7f7; padding: 1em; overflow-x: auto; font-size: 0.85em; }
.facts td { text-align: left; } .notes { color: #865; font-size: 0.9em; }
)";

}  // namespace

void writeReport(const Report& r, const std::filesystem::path& html) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << escapeHtml(r.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  o << "<h1>" << escapeHtml(r.title) << "</h1>\n";
  if (!r.summary.empty()) {
    o << "<h2>Summary</h2>\n";
    for (const std::string& p : r.summary) o << "<p>" << escapeHtml(p) << "</p>\n";
  }
  if (!r.facts.empty()) {
    o << "<table class=\"facts\">\n";
    for (const auto& [k, v] : r.facts)
      o << "<tr><th>" << escapeHtml(k) << "</th><td>" << escapeHtml(v) << "</td></tr>\n";
    o << "</table>\n";
  }
  for (const ReportList& l : r.lists) {
    o << "<h2>" << escapeHtml(l.title) << "</h2>\n<ul>\n";
    for (const auto& item : l.items) o << "<li>" << escapeHtml(item) << "</li>\n";
    o << "</ul>\n";
  }
  for (const ReportTable& t : r.tables) {
    o << "<h2>" << escapeHtml(t.title) << "</h2>\n<table>\n<tr>";
    for (const auto& h : t.header) o << "<th>" << escapeHtml(h) << "</th>";
    o << "</tr>\n";
    for (const auto& row : t.rows) {
      o << "<tr>";
      for (const auto& c : row) o << "<td>" << escapeHtml(c) << "</td>";
      o << "</tr>\n";
    }
    o << "</table>\n";
  }
  std::vector<std::string> sections;
  for (const auto& f : r.figures)
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) sections.push_back(f.section);
  int number = 0;
  for (const auto& section : sections) {
    o << "<h2>" << escapeHtml(section.empty() ? "Figures" : section) << "</h2>\n";
    for (const auto& f : r.figures) {
      if (f.section != section) continue;
      ++number;
      o << "<figure id=\"fig" << number << "\">\n<a href=\"" << escapeHtml(f.file) << "\"><img src=\""
        << escapeHtml(f.file) << "\" alt=\"" << escapeHtml(f.file) << "\" loading=\"lazy\"></a>\n"
        << "<figcaption><b>Figure " << number << ".</b> " << escapeHtml(f.caption) << "</figcaption>\n</figure>\n";
    }
  }
  if (!r.notes.empty()) {
    o << "<h2>Not drawn</h2>\n<ul class=\"notes\">\n";
    for (const auto& n : r.notes) o << "<li>" << escapeHtml(n) << "</li>\n";
    o << "</ul>\n";
  }
  o << "<h2>Configuration</h2>\n<pre>" << escapeHtml(r.config.is_null() ? std::string("(none)") : r.config.dump(2, ' ', false, nlohmann::json::error_handler_t::replace))
    << "</pre>\n</body>\n</html>\n";

  const auto tmp = html.parent_path() / ("." + html.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << o.str();
    if (!out) throw RenderError("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, html, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RenderError("cannot rename the report into place: " + html.string());
  }
}

}  // namespace silodem::render::detail
