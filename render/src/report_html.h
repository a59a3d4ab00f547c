#pragma once
// Internal: report.html, a static page that opens from disk: the config as pretty JSON, the
// headline numbers (lists, tables) and every figure with its caption.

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
};

// A bulleted list under its own heading (e.g. recommendations), shown before the tables.
struct ReportList {
  std::string title;
  std::vector<std::string> items;
};

struct Report {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // study, preset, commit, ...
  std::vector<std::string> summary;  // sentences, shown first under "Summary"
  std::vector<ReportList> lists;
  std::vector<ReportTable> tables;
  std::vector<ReportFigure> figures;
  std::vector<std::string> notes;  // pieces skipped
  nlohmann::json config;
};

// Written atomically (temporary file, then rename). Throws RenderError when it cannot write.
void writeReport(const Report& report, const std::filesystem::path& html);

std::string escapeHtml(const std::string& s);

}  // namespace silodem::render::detail
