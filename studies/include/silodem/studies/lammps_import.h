#pragma once
// `silodem import lammps DIR`: a study run by LAMMPS from an exported deck (lammps_deck.h),
// measured by silodem's own code (snapshot.h) into the same result.json, snapshot CSVs and,
// through render, figures and report as a silodem run. Provenance names the engine, its
// version and its MPI ranks, read from the runs' log files.
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/studies/study.h"

namespace silodem::studies {

// The export folder is unusable: no or a damaged manifest, a run's dumps missing or damaged,
// or a dump that does not fit its run. The message names the file. (Bad input: exit 2.)
struct LammpsImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads exportDir's manifest and every run's dumps and writes outDir/result.json (and the
// snapshot CSVs); returns the result. `provenance` is silodem's, which measured the run.
nlohmann::json importLammps(const std::string& exportDir, const std::string& outDir, const Provenance& provenance);

}  // namespace silodem::studies
