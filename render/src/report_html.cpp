#include "report_html.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <system_error>

#include "silodem/render/render_error.h"
#include "text_file.h"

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

std::string folderName(const std::filesystem::path& dir) {
  std::filesystem::path whole = std::filesystem::absolute(dir).lexically_normal();
  if (whole.filename().empty()) whole = whole.parent_path();
  return whole.filename().string();
}

std::string withoutFolder(std::string text, const std::filesystem::path& dir) {
  const std::string forms[] = {std::filesystem::absolute(dir).lexically_normal().string(),
                               dir.lexically_normal().string(), dir.string()};
  for (std::string prefix : forms) {
    while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
    if (prefix.empty() || prefix == ".") continue;
    prefix += '/';
    for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at))
      text.erase(at, prefix.size());
  }
  return text;
}

std::string urlPath(const std::string& path) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string whenText(const std::string& iso) {
  if (iso.size() == 20 && iso[10] == 'T' && iso.back() == 'Z') return iso.substr(0, 10) + " " + iso.substr(11, 8) + " UTC";
  return iso;
}

const char* pageStyle() {
  // System fonts only: a page that fetched a web font would not open the same offline.
  return R"(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 2em auto; max-width: 1300px;
       color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } .subtitle { color: #555; margin-top: 0; }
h2 { font-size: 1.3em; border-bottom: 1px solid #ccc; margin-top: 2em; }
a { color: #1a4f8b; }
nav.toc { background: #f7f7f7; border: 1px solid #ddd; padding: 0.5em 1.5em; display: inline-block; }
nav.toc ol { margin: 0.3em 0; padding-left: 1.2em; } nav.toc li { margin: 0.1em 0; }
.up { float: right; font-size: 0.95em; }
table { border-collapse: collapse; margin: 1em 0; }
th, td { border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; white-space: nowrap; }
.tablenote { font-size: 0.9em; color: #444; max-width: 1200px; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.95em; color: #444; max-width: 1200px; }
pre { background: #f7f7f7; padding: 1em; overflow-x: auto; font-size: 0.85em; }
.facts td { text-align: left; } .notes { color: #865; font-size: 0.9em; }
.runs img { width: 260px; border: 1px solid #ddd; } .runs td { text-align: left; }
@media print {
  body { max-width: none; margin: 0; font-size: 10pt; }
  .up { display: none; }
  nav.toc { display: block; border: none; background: none; padding: 0; }
  h2 { break-after: avoid; }
  figure, tr { break-inside: avoid; }
  table { width: 100%; font-size: 9pt; }
  td.num { white-space: normal; }
  /* Two charts a page; the tall particle renders keep to half a page too. */
  figure img { max-height: 42vh; width: auto; border: none; }
  pre { white-space: pre-wrap; }
  a { color: inherit; text-decoration: none; }
}
)";
}

namespace {

// Heading ids: "sec-" and a running number, so that any title is safe in a URL fragment.
class Headings {
 public:
  std::string add(const std::string& title) {
    const std::string id = "sec-" + std::to_string(entries_.size() + 1);
    entries_.push_back({id, title});
    return "<h2 id=\"" + id + "\">" + escapeHtml(title) + "</h2>\n";
  }
  std::string toc() const {
    std::ostringstream o;
    o << "<nav class=\"toc\"><b>Contents</b>\n<ol>\n";
    for (const auto& [id, title] : entries_)
      o << "<li><a href=\"#" << id << "\">" << escapeHtml(title) << "</a></li>\n";
    o << "</ol>\n</nav>\n";
    return o.str();
  }

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

void table(std::ostream& o, const ReportTable& t) {
  o << "<table>\n<tr>";
  for (const auto& h : t.header) o << "<th>" << escapeHtml(h) << "</th>";
  o << "</tr>\n";
  for (const auto& row : t.rows) {
    o << "<tr>";
    for (const auto& c : row) {
      // Numbers (with their errors and units) right-aligned, so that their digits line up; words left.
      const unsigned char first = c.empty() ? ' ' : static_cast<unsigned char>(c.front());
      const bool number = std::isdigit(first) || first == '+' || first == '-' || first == '.';
      o << (number ? "<td class=\"num\">" : "<td>") << escapeHtml(c) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</table>\n";
  if (!t.note.empty()) o << "<p class=\"tablenote\">" << escapeHtml(t.note) << "</p>\n";
}

}  // namespace

std::string reportHtml(const Report& r) {
  Headings h;
  std::ostringstream body;
  if (!r.summary.empty()) {
    body << h.add("Summary");
    for (const std::string& p : r.summary) body << "<p>" << escapeHtml(p) << "</p>\n";
  }
  if (!r.facts.empty()) {
    body << h.add("Provenance") << "<table class=\"facts\">\n";
    for (const auto& [k, v] : r.facts)
      body << "<tr><th>" << escapeHtml(k) << "</th><td>" << escapeHtml(v) << "</td></tr>\n";
    body << "</table>\n";
  }
  for (const ReportList& l : r.lists) {
    body << h.add(l.title) << "<ul>\n";
    for (const auto& item : l.items) body << "<li>" << escapeHtml(item) << "</li>\n";
    body << "</ul>\n";
  }
  for (const ReportTable& t : r.tables) {
    body << h.add(t.title);
    table(body, t);
  }
  std::vector<std::string> sections;
  for (const auto& f : r.figures)
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) sections.push_back(f.section);
  int number = 0;
  for (const auto& section : sections) {
    body << h.add("Figures: " + (section.empty() ? std::string("other") : section));
    for (const auto& f : r.figures) {
      if (f.section != section) continue;
      ++number;
      body << "<figure id=\"fig" << number << "\">\n<a href=\"" << escapeHtml(urlPath(f.file)) << "\"><img src=\""
           << escapeHtml(urlPath(f.file)) << "\" alt=\"Figure " << number << ": " << escapeHtml(f.file)
           << "\" loading=\"lazy\"></a>\n<figcaption><b>Figure " << number << ".</b> " << escapeHtml(f.caption)
           << "</figcaption>\n</figure>\n";
    }
  }
  if (!r.files.empty()) {
    body << h.add("Files") << "<ul>\n";
    for (const ReportLink& l : r.files) {
      if (l.href.empty()) {  // a sentence about files, no link
        body << "<li>" << escapeHtml(l.what) << "</li>\n";
        continue;
      }
      body << "<li><a href=\"" << escapeHtml(urlPath(l.href)) << "\">" << escapeHtml(l.text) << "</a>"
           << (l.what.empty() ? "" : ": " + escapeHtml(l.what)) << "</li>\n";
    }
    body << "</ul>\n";
  }
  if (!r.notes.empty()) {
    body << h.add("Not drawn") << "<ul class=\"notes\">\n";
    for (const auto& n : r.notes) body << "<li>" << escapeHtml(n) << "</li>\n";
    body << "</ul>\n";
  }
  body << h.add("Configuration") << "<pre>"
       << escapeHtml(r.config.is_null() ? std::string("(none)")
                                        : r.config.dump(2, ' ', false, nlohmann::json::error_handler_t::replace))
       << "</pre>\n";

  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" << escapeHtml(r.title)
    << "</title>\n<style>" << pageStyle() << "</style>\n</head>\n<body>\n";
  if (!r.up.href.empty())
    o << "<p class=\"up\"><a href=\"" << escapeHtml(urlPath(r.up.href)) << "\">" << escapeHtml(r.up.text) << "</a></p>\n";
  o << "<h1>" << escapeHtml(r.title) << "</h1>\n";
  if (!r.subtitle.empty()) o << "<p class=\"subtitle\">" << escapeHtml(r.subtitle) << "</p>\n";
  o << h.toc() << body.str() << "</body>\n</html>\n";
  return o.str();
}

void writeReport(const Report& r, const std::filesystem::path& html) { writeTextAtomic(reportHtml(r), html); }

}  // namespace silodem::render::detail
