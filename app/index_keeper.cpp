#include "index_keeper.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "commands.h"
#ifdef SILODEM_HAVE_RENDER
#include "silodem/render/output_index.h"
#endif

namespace silodem::app {

namespace fs = std::filesystem;

namespace {

fs::path folderOf(const std::string& runDir) { return fs::absolute(runDir).lexically_normal().parent_path(); }

}  // namespace

bool keepsIndex(const std::string& runDir) {
  std::error_code ec;
  const fs::path folder = folderOf(runDir);
  return folder == fs::absolute(kDefaultOutputFolder).lexically_normal() || fs::exists(folder / "index.html", ec);
}

std::optional<std::string> updateIndexOf(const std::string& runDir, bool quiet) {
#ifdef SILODEM_HAVE_RENDER
  if (!keepsIndex(runDir)) return std::nullopt;
  try {
    // The index names itself relative to where the user ran silodem, as the run folders are.
    const fs::path written = render::writeOutputIndex(folderOf(runDir));
    std::error_code ec;
    const fs::path shown = fs::relative(written, fs::current_path(), ec);
    return (ec || shown.empty() ? written : shown).string();
  } catch (const std::exception& e) {
    if (!quiet) std::fprintf(stderr, "silodem: the output folder's index.html not updated: %s\n", e.what());
  }
#else
  (void)runDir;
  (void)quiet;
#endif
  return std::nullopt;
}

int indexCommand(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    std::fprintf(stderr, "silodem: index: %s: no such folder\n", folder.c_str());
    return kExitBadInput;
  }
#ifdef SILODEM_HAVE_RENDER
  try {
    const fs::path written = render::writeOutputIndex(folder);
    std::printf("index: %s\n", written.string().c_str());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silodem: index: %s\n", e.what());
    return kExitFailed;
  }
#else
  std::fprintf(stderr, "silodem: built without the render library (SILODEM_RENDER=OFF)\n");
  return kExitFailed;
#endif
}

}  // namespace silodem::app
