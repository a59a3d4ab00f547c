#pragma once
// A study as LAMMPS input (`silodem export lammps`): one data file a replica's packing, one
// input file a wall run, and a manifest that says which dump is which snapshot or series
// sample, so that `silodem import lammps` (lammps_import.h) measures LAMMPS's run with the
// code that measures silodem's. docs/lammps.md says what the deck does and why.
//
// What a run's input does, in LAMMPS (Debian's 29 Sep 2021 build; the facts it relies on are
// pinned by tests/test_lammps.cpp):
//   - gran/hooke/history, the model silodem implements, with the config's parameters; the base
//     grains (type 2) frozen (`fix freeze`, so a base contact's effective mass is the mobile
//     grain's, as in silodem) and their pairs among themselves excluded, as silodem skips them;
//   - the floor a wall/gran plane and the side wall a wall/gran/region cylinder whose region
//     moves by a variable. Re-issuing a wall fix resets its contact springs, so the wall is one
//     fix for the whole program: it moves at v_s for the steps silodem's wall moves and stops;
//   - preload (default on): a data file cannot carry the packing's tangential springs, so the
//     packing first settles again in LAMMPS, wall at rest, to the pour's kinetic energy
//     threshold; the wall program then starts at step 0 (reset_timestep). A packing poured by
//     LAMMPS (lammps_pour.h) comes as a restart file, springs included, and needs none;
//   - one `run` for the move and the relaxation (splitting a run changes the dashpot's
//     velocities at the split), with `fix halt` at silodem's relaxation checks; grains and pair
//     contacts dumped at every snapshot and series step of silodem's schedule.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/engine/simulation.h"
#include "silodem/studies/results/study_result.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

inline constexpr int kLammpsManifestVersion = 1;
inline constexpr const char* kLammpsManifestName = "manifest.json";

// One wall run as a LAMMPS job. Steps count from the start of the wall program (step 0 of the
// LAMMPS run after the preload).
struct LammpsRun {
  std::string tag;     // "run0", "replica1-run0": silodem's run tags
  int replica = 0;
  double speed = 0;    // v_s, d/tau
  std::string input;   // "in.run0", relative to the export folder
  std::string data;    // the packing's data file
  std::string dumpDir; // "dumps/run0"
  std::string log;     // "log.run0.lammps", where the README's command line writes it
  int64_t moveSteps = 0, seriesSteps = 0;
  int64_t relaxChecks = 0;  // the relaxation ends after at most this many series intervals
  // The moving snapshots (label, step); start is step 0, stop moveSteps, relaxed the last step.
  std::vector<std::pair<std::string, int64_t>> moving;
  std::vector<double> beyondMove;  // snapshot distances this run's wall does not reach
  int64_t lastStep() const { return moveSteps + relaxChecks * seriesSteps; }
};

struct LammpsPacking {
  int replica = 0;
  uint64_t seed = 0;
  std::string data;  // what the runs read: packing<k>.data, or pour<k>.restart (poured by LAMMPS)
  int64_t nMobile = 0, nBase = 0;
  std::optional<PourInfo> pour;  // silodem's pour record; a LAMMPS pour's comes from its log
  // A LAMMPS pour (lammps_pour.h); empty when silodem poured the packing.
  std::string baseData, pourInput, pourLog, pourDumpDir;
  double pourRate = 0;  // grains per tau as fix pour inserts them
  bool pouredByLammps() const { return !pourInput.empty(); }
};

struct LammpsManifest {
  int version = kLammpsManifestVersion;
  std::string study, preset;
  nlohmann::json config;  // the resolved config (toJson)
  bool preload = true;
  std::string pouredBy = "silodem";  // or "lammps": every packing poured by the deck
  std::string silodemVersion, silodemCommit;
  std::vector<LammpsPacking> packings;
  std::vector<LammpsRun> runs;
};

nlohmann::json toJson(const LammpsManifest& m);
// Throws ResultFormatError naming the missing or ill-typed entry.
LammpsManifest lammpsManifestFromJson(const nlohmann::json& j);

// The LAMMPS data file of a state: atom_style sphere, type 1 mobile, type 2 base, LAMMPS ids
// = silodem ids + 1 (LAMMPS refuses id 0), velocities and spins; x and y boxed to R + 1 d, z
// from 1 d below the floor to 10 d above the highest grain, or to boxTop if that is higher.
std::string lammpsDataText(const ParticleArrays& p, double cylinderRadius, double floorZ, const std::string& title,
                           double boxTop = 0);

// How a run's input starts: from the data file as it is (no springs), from the data file
// settled again in LAMMPS first (the preload), or from the restart of a LAMMPS pour.
enum class LammpsRunStart { Data, DataPreloaded, Restart };

// The input file of one run, for the config `cfg` (of the run's replica).
std::string lammpsRunInput(const StudyConfig& cfg, const LammpsRun& run, LammpsRunStart start);

// The plan of run `tag` at `speed`, from silodem's own schedule (wall_run.h).
LammpsRun lammpsRunPlan(const StudyConfig& cfg, double speed, const std::string& tag, int replica);

// Throws ConfigError for what the deck cannot express: the Hertz law (the deck writes
// gran/hooke/history) and the tradeoff study (a grid of small runs, not a wall program).
void checkLammpsExportable(const StudyConfig& cfg);

struct LammpsExportOptions {
  bool preload = true;
  std::string silodemVersion, silodemCommit;
};

// Writes into outDir (which must exist): packing<k>.data, in.<tag> for every run, dumps/<tag>/,
// manifest.json and README. `packings[k]` is replica k's packing (its pour record optional).
void exportLammps(const StudyConfig& cfg, const std::vector<EngineState>& packings,
                  const std::vector<std::optional<PourInfo>>& pours, const std::string& outDir,
                  const LammpsExportOptions& options);

// The same deck with the packings poured by LAMMPS (lammps_pour.h): base<k>.data (silodem's
// rough base of replica k), in.pour<k>, which writes pour<k>.restart, and the runs reading it
// (no preload: the restart keeps the springs). options.preload is ignored.
void exportLammpsWithPour(const StudyConfig& cfg, const std::string& outDir, const LammpsExportOptions& options);

}  // namespace silodem::studies
