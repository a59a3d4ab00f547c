#pragma once
// What the tests that run LAMMPS beside silodem share: finding `lmp`, a fresh folder, running
// one input, and a packing poured by silodem.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <string>

#include "silodem/engine/simulation.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/study.h"

namespace silodem::testing {

inline bool haveLmp() { return std::system("command -v lmp >/dev/null 2>&1") == 0; }

inline std::filesystem::path freshDir(const std::string& name) {
  std::random_device rd;
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("silodem-deck-" + name + "-" + std::to_string(rd()));
  std::filesystem::create_directories(d);
  return d;
}

// One rank, one thread; an assertion failure names the log.
inline void runLmp(const std::filesystem::path& dir, const std::string& input, const std::string& log) {
  const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 lmp -in " + input + " -log " + log +
                          " -screen none";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "lmp failed; see " << (dir / log);
}

// The tiny upward sweep's config (its pour: 400 grains in R = 3 d) with a short program, so that
// LAMMPS runs it in a second and dumps every 100 steps: 500 steps of movement, a snapshot
// half-way, 300 of relaxation.
inline studies::StudyConfig shortTinyRun() {
  return studies::resolveConfig("upward-sweep", "tiny", "",
                                {"measure.series_interval=0.01", "sweep.move_distance=0.005",
                                 "sweep.snapshot_distances=[0.0025]", "sweep.relax_max_time=0.03",
                                 "sweep.relax_threshold=1e-12", "packing.replicas=1"})
      .config;
}

inline EngineState pouredPacking(const studies::StudyConfig& cfg, const std::filesystem::path& cache,
                                 std::optional<studies::PourInfo>* pour) {
  nlohmann::json header;
  const std::string path = studies::ensurePacking(cfg, studies::toJson(cfg), cache.string(), {}, pour);
  return studies::loadStateFile(path, header);
}

}  // namespace silodem::testing
