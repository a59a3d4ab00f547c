#include "lammps_commands.h"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "git_commit.h"
#include "index_keeper.h"
#include "output_checks.h"
#include "progress_printer.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/lammps_deck.h"
#include "silodem/studies/lammps_import.h"
#include "silodem/studies/lammps_pour.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/strict_json.h"
#include "silodem/studies/study.h"

namespace silodem::app {

namespace fs = std::filesystem;

int exportLammpsCommand(const ExportOptions& o) {
  studies::ResolvedConfig rc;
  try {
    rc = studies::resolveConfig(o.study, o.preset, o.configFile, o.sets);
    studies::checkLammpsExportable(rc.config);
    if (o.lammpsPour) {
      if (!o.preload)
        throw studies::ConfigError("--no-preload", "given with --lammps-pour", "one of the two",
                                   "a LAMMPS pour's restart keeps the packing's springs, so its runs have no preload");
      studies::lammpsPourPlan(rc.config);  // a rate fix pour cannot insert is refused here
    }
    checkRunOutput(o.outDir);
    std::error_code ec;
    // Dumps of an earlier deck in the folder would be read as this one's.
    if (fs::exists(o.outDir, ec) && !fs::is_empty(o.outDir, ec))
      throw studies::ConfigError("--out", studies::jsonText(o.outDir), "a new or empty folder",
                                 "it holds files (an earlier deck's dumps would be taken for this one's)");
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: export lammps: %s\n", e.what());
    return kExitBadInput;
  }
  studies::LammpsExportOptions eo;
  eo.preload = o.preload;
  eo.silodemVersion = SILODEM_VERSION;
  eo.silodemCommit = kGitCommit;
  if (o.lammpsPour) {
    try {
      fs::create_directories(o.outDir);
      studies::exportLammpsWithPour(rc.config, o.outDir, eo);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "silodem: export lammps: %s\n", e.what());
      return kExitFailed;
    }
    std::printf("LAMMPS deck: %s, LAMMPS pours the packings (see %s/README)\n", o.outDir.c_str(), o.outDir.c_str());
    return kExitOk;
  }
  // The packings are silodem's: poured here (or taken from the cache a run would use).
  const std::string cache = o.cacheDir.empty() ? (fs::path(kDefaultOutputFolder) / "packings").string() : o.cacheDir;
  ProgressPrinter printer(o.quiet);
  studies::RunControl control;
  control.progress = [&](const studies::Progress& p) { printer(p); };
  control.progressInterval = rc.config.progress_interval;
  std::vector<EngineState> packings;
  std::vector<std::optional<studies::PourInfo>> pours;
  try {
    for (int k = 0; k < rc.config.packing.replicas; ++k) {
      const studies::StudyConfig kCfg = studies::replicaConfig(rc.config, k);
      const nlohmann::json kJson = studies::toJson(kCfg);
      std::optional<studies::PourInfo> pour;
      const std::string path = studies::ensurePacking(kCfg, kJson, cache, control, &pour);
      nlohmann::json header;
      packings.push_back(studies::loadStateFile(path, header));
      pours.push_back(pour);
    }
    printer.finishLine();
    fs::create_directories(o.outDir);
    studies::exportLammps(rc.config, packings, pours, o.outDir, eo);
  } catch (const studies::StateFileError& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: export lammps: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: export lammps: %s\n", e.what());
    return kExitFailed;
  }
  std::printf("LAMMPS deck: %s (see %s/README)\n", o.outDir.c_str(), o.outDir.c_str());
  return kExitOk;
}

int importLammpsCommand(const ImportOptions& o) {
  const std::string out = o.outGiven ? o.outDir : freshOutDir("lammps-import");
  try {
    checkRunOutput(out);
    studies::importLammps(o.exportDir, out, {SILODEM_VERSION, kGitCommit, SILODEM_BUILD_TYPE});
  } catch (const studies::LammpsImportError& e) {
    std::fprintf(stderr, "silodem: import lammps: %s\n", e.what());
    return kExitBadInput;
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: import lammps: %s/manifest.json: its config is refused: %s\n", o.exportDir.c_str(),
                 e.what());
    return kExitBadInput;
  } catch (const studies::StateFileError& e) {
    std::fprintf(stderr, "silodem: import lammps: %s\n", e.what());
    return kExitBadInput;
  }
  int rcode = kExitOk;
  if (o.render) rcode = renderCommand(out, o.quiet);
  std::printf("results: %s/result.json\n", out.c_str());
  if (o.render && rcode == kExitOk) std::printf("report:  %s/report.html\n", out.c_str());
  return rcode;
}

}  // namespace silodem::app
