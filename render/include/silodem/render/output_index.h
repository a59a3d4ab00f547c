#pragma once
// index.html of an output folder (silodem-out/ by default): one row a run folder inside it
// (a study's result.json, a comparison's compare.json), newest first, with its study, preset,
// date, headline numbers, a thumbnail and a link to its page. `silodem`, `silodem run`,
// `silodem render` and `silodem compare` rewrite it after each page they write, so it lists
// what the folder holds now.

#include <filesystem>
#include <string>
#include <vector>

namespace silodem::render {

struct IndexEntry {
  std::string folder;              // the run folder's name, relative to the index
  std::string kind;                // "upward-sweep", "tradeoff", "compare", ...
  std::string preset;
  std::string date;                // when the run started, for people ("2026-12-16 20:45:06 UTC")
  std::string status;              // "complete", "partial" or why it cannot be read
  bool readable = true;            // false: listed last, with the reason as its status
  std::vector<std::string> headlines;
  std::string page;                // relative to the index: "<folder>/report.html"; empty: none yet
  std::string thumbnail;           // relative to the index; empty: none
};

// The run folders directly inside `folder`, newest first (the unreadable last). A folder whose result cannot be read
// is listed with the reason as its status, never skipped silently.
std::vector<IndexEntry> indexEntries(const std::filesystem::path& folder);

// Writes <folder>/index.html atomically and returns its path. Throws RenderError when it
// cannot write.
std::filesystem::path writeOutputIndex(const std::filesystem::path& folder);

}  // namespace silodem::render
