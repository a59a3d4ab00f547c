#pragma once
// `silodem export lammps` and `silodem import lammps`: a study handed to LAMMPS whole and its
// dumps taken back into silodem's measurements (studies/lammps_deck.h, lammps_import.h).
#include <string>
#include <vector>

namespace silodem::app {

struct ExportOptions {
  std::string study, preset = "quick", configFile, outDir, cacheDir;
  std::vector<std::string> sets;
  bool preload = true;
  bool lammpsPour = false;  // LAMMPS pours the packings (lammps_pour.h); no preload then
  bool quiet = false;
};

struct ImportOptions {
  std::string exportDir, outDir;
  bool outGiven = false;
  bool render = true;
  bool quiet = false;
};

// 0 written; 2 bad input (config, an --out that is not new or empty, a study the deck cannot
// express); 1 a pour that failed.
int exportLammpsCommand(const ExportOptions& options);
// 0 imported (and rendered); 2 a missing or damaged manifest or dump, named; 1 render failed.
int importLammpsCommand(const ImportOptions& options);

}  // namespace silodem::app
