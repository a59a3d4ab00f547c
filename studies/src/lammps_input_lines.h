#pragma once
// The commands every LAMMPS input of an export shares (lammps_deck.cpp, lammps_pour.cpp): one
// definition of the model, the walls and the dumps for the pour and the wall runs.
#include <cstdint>
#include <string>

#include "silodem/studies/study_config.h"

namespace silodem::studies::lammps_lines {

// Every digit a double has, as LAMMPS parses it.
std::string number(double x);
std::string number(int64_t x);

// Reading the grains (read_data of a data file, or read_restart of a restart, which keeps the
// pair style, its springs and the groups), the model, the frozen base, the floor, the side wall
// (region `can`, displaced by the variable zw: 0 here), v_keg (the kinetic energy per mobile
// grain, translational plus rotational) and thermo every `thermoEvery` steps. The wall fixes
// have the same IDs and styles in every input, so a restart gives them their springs back.
std::string scene(const StudyConfig& cfg, const std::string& file, bool restart, int64_t thermoEvery);

// A grain dump and a pair dump named `grains`/`pairs` into these files (with the pair computes
// they read), every step, with every digit; the import reads their columns by name.
std::string dumps(const std::string& grainFiles, const std::string& pairFiles);

}  // namespace silodem::studies::lammps_lines
