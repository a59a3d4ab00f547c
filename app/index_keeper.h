#pragma once
// Which output folders keep an index.html of their runs (render/output_index.h), and keeping it
// current after a run's page is written. The default output folder ./silodem-out keeps one,
// and so does any folder that already has one (made by `silodem index FOLDER`); a run given
// --out elsewhere does not write into a folder of the user's that never asked for an index.
#include <optional>
#include <string>

namespace silodem::app {

inline constexpr const char* kDefaultOutputFolder = "silodem-out";

// True when the folder holding `runDir` keeps an index.
bool keepsIndex(const std::string& runDir);

// Rewrites the index of the folder holding `runDir` where it keeps one; returns its path, or
// nothing (none kept, or built without render). A failure to write is told on stderr, not fatal:
// the run's own results are already in place.
std::optional<std::string> updateIndexOf(const std::string& runDir, bool quiet);

// `silodem index [FOLDER]`: writes FOLDER/index.html. 0 done, 1 not written, 2 no such folder.
int indexCommand(const std::string& folder);

}  // namespace silodem::app
