#pragma once
// Internal: the static HTML pages (report.html, compare.html): a title, a table of contents,
// the summary in sentences, the provenance, lists, tables of headline numbers, every figure
// with its caption grouped by section, links to the data files, and the config. The page
// opens from disk anywhere: relative links only, the style inline, no script, no network, and a
// print stylesheet so that it prints to PDF as a document.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace silodem::render::detail {

struct ReportFigure {
  std::string file;     // relative to the report, e.g. "figures/run0-stress.png"
  std::string caption;
  std::string section;  // figures are grouped under these headings, in first-seen order
};

struct ReportTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // a sentence under the table (what the errors are, ...)
};

// A bulleted list under its own heading (e.g. recommendations), shown before the tables.
struct ReportList {
  std::string title;
  std::vector<std::string> items;
};

// A link to a file of the run, relative to the page, with what it holds (href empty: a line of
// text about files, without a link).
struct ReportLink {
  std::string href;
  std::string text;
  std::string what;
};

struct Report {
  std::string title;
  std::string subtitle;  // one line under the title
  ReportLink up;         // the output folder's index, when there is one (href empty: none)
  std::vector<std::pair<std::string, std::string>> facts;  // shown under "Provenance"
  std::vector<std::string> summary;  // sentences, shown first under "Summary"
  std::vector<ReportList> lists;
  std::vector<ReportTable> tables;
  std::vector<ReportFigure> figures;
  std::vector<ReportLink> files;     // the data files, under "Files"
  std::vector<std::string> notes;    // pieces skipped
  nlohmann::json config;
};

// The page's HTML. Every heading has an id, listed in the table of contents.
std::string reportHtml(const Report& report);

// Written atomically (temporary file, then rename). Throws RenderError when it cannot write.
void writeReport(const Report& report, const std::filesystem::path& html);

std::string escapeHtml(const std::string& s);

// A folder's own name ("upward-sweep-20261216-204506", also for "dir/" and "."): pages are
// shared, so they never show the machine's absolute paths.
std::string folderName(const std::filesystem::path& dir);

// `text` (a message that may name files) with every mention of `dir`'s path, as given and as an
// absolute path, made relative to it: messages on a shared page name no machine paths.
std::string withoutFolder(std::string text, const std::filesystem::path& dir);

// A relative path for an href: each character outside the unreserved set and '/' percent-encoded,
// so that a folder named with '#', '%', '?' or a space still links.
std::string urlPath(const std::string& path);

// "2026-12-16T20:45:06Z" (result.json's times) as "2026-12-16 20:45:06 UTC"; other text as it is.
std::string whenText(const std::string& iso);

// The stylesheet every page shares: screen and print.
const char* pageStyle();

}  // namespace silodem::render::detail
