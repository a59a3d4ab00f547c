#include "commands.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include "progress_printer.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/study.h"
#ifdef SILODEM_HAVE_RENDER
#include "silodem/render/study_renderer.h"
#endif

namespace silodem::app {

namespace fs = std::filesystem;

namespace {

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", std::localtime(&t));
  return b;
}

// A fresh folder for a run, never one that holds an earlier result.
std::string freshOutDir(const std::string& study) {
  const std::string base = "silodem-out/" + study + "-" + timestamp();
  std::string dir = base;
  for (int k = 2; fs::exists(dir); ++k) dir = base + "-" + std::to_string(k);
  return dir;
}

// Refuses an output folder that cannot be created or written, before anything is written.
void checkWritable(const std::string& dir) {
  fs::path p = fs::absolute(dir);
  while (!p.empty() && !fs::exists(p)) p = p.parent_path();
  if (p.empty() || !fs::is_directory(p) || ::access(p.c_str(), W_OK) != 0)
    throw studies::ConfigError("--out", "\"" + dir + "\"", "a folder that can be created and written",
                               std::string("cannot write in ") + p.string() + ": " + std::strerror(errno ? errno : EACCES));
  if (fs::exists(dir) && fs::exists(fs::path(dir) / "result.json"))
    throw studies::ConfigError("--out", "\"" + dir + "\"", "a folder without an earlier result.json",
                               "it already holds a result; use `silodem resume` or another folder");
}

studies::Provenance provenance() {
  return {SILODEM_VERSION, SILODEM_GIT, SILODEM_BUILD_TYPE};
}

}  // namespace

int renderCommand(const std::string& dir, bool quiet) {
#ifdef SILODEM_HAVE_RENDER
  try {
    render::RenderStudyOptions o;
    if (!quiet) o.log = [](const std::string& m) { std::fprintf(stderr, "render: %s\n", m.c_str()); };
    const auto files = render::renderStudy(dir, o);
    if (!quiet) std::fprintf(stderr, "render: %zu files written in %s\n", files.size(), dir.c_str());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silodem: render %s: %s\n", dir.c_str(), e.what());
    return kExitBadInput;
  }
#else
  std::fprintf(stderr, "silodem: built without the render library (SILODEM_RENDER=OFF)\n");
  (void)dir; (void)quiet;
  return kExitFailed;
#endif
}

int runCommand(const RunOptions& o) {
  studies::ResolvedConfig rc;
  std::string outDir;
  try {
    std::vector<std::string> sets = o.sets;
    if (o.threads != 0) sets.push_back("threads=" + std::to_string(o.threads));
    rc = studies::resolveConfig(o.study, o.preset, o.configFile, sets);
    outDir = o.outDir.empty() ? freshOutDir(o.study) : o.outDir;
    checkWritable(outDir);
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  }
  ProgressPrinter printer(o.quiet);
  studies::StudyOptions so;
  so.outDir = outDir;
  so.packingCache = (fs::absolute(outDir).parent_path() / "packings").string();
  so.provenance = provenance();
  so.control.progress = [&](const studies::Progress& p) { printer(p); };
  so.control.progressInterval = rc.config.progress_interval;
  try {
    studies::runStudy(rc.config, rc.json, so);
  } catch (const studies::NumericalFailure& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: stopped, the run went numerically wrong: %s\n", e.what());
    return kExitNumerical;
  } catch (const studies::StateFileError& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: %s failed: %s\n", o.study.c_str(), e.what());
    return kExitFailed;
  }
  printer.finishLine();
  int rcode = kExitOk;
  if (o.render) rcode = renderCommand(outDir, o.quiet);
  std::printf("results: %s/result.json\n", outDir.c_str());
  if (o.render && rcode == kExitOk) {
    std::printf("figures: %s/figures/\n", outDir.c_str());
    std::printf("report:  %s/report.html\n", outDir.c_str());
  }
  return rcode;
}

int defaultCommand(bool quiet) {
  for (const char* study : {"upward-sweep", "downward-sweep"}) {
    RunOptions o;
    o.study = study;
    o.quiet = quiet;
    if (!quiet) std::fprintf(stderr, "silodem: running %s (preset quick)\n", study);
    const int rc = runCommand(o);
    if (rc != kExitOk) return rc;
  }
  return kExitOk;
}

int listCommand() {
  for (const studies::StudyInfo& s : studies::listStudies())
    for (const studies::PresetInfo& p : s.presets)
      std::printf("%-16s --preset %-6s %s: %s\n", s.name.c_str(), p.name.c_str(), s.description.c_str(),
                  p.description.c_str());
  return kExitOk;
}

int showCommand(const std::string& study, const std::string& preset) {
  try {
    const studies::ResolvedConfig rc = studies::resolveConfig(study, preset, "", {});
    std::cout << rc.json.dump(2) << "\n";
    return kExitOk;
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace silodem::app
