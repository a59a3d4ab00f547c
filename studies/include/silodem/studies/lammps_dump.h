#pragma once
// Reading the dumps of an exported deck (lammps_deck.h) back into silodem's view of a state:
// the grains (custom dump: id type radius mass x y z vx vy vz omegax omegay omegaz and the
// two wall fixes' contact arrays) and the pair contacts (local dump: patom1 patom2 and
// pair/local's dist force fx fy fz p1 p2 p3 p4). Columns are found by name.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "silodem/engine/simulation.h"

namespace silodem::studies {

// A damaged, truncated or unexpected dump; the message names the file and the line.
struct LammpsDumpError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LammpsGrains {
  int64_t step = 0;
  ParticleArrays particles;  // sorted by silodem id (LAMMPS id - 1); type 2 is immobile
  std::vector<ContactRecord> wallContacts;  // side wall and floor, from the fixes' arrays
};

struct LammpsPairs {
  int64_t step = 0;
  std::vector<int64_t> idI, idJ;  // silodem ids
  std::vector<Vec3> normalForce, tangentialForce;  // on i
  std::vector<double> distance, ft;
};

LammpsGrains readLammpsGrains(const std::string& path);
LammpsPairs readLammpsPairs(const std::string& path);

// The state's contacts in silodem's form: pairs by the grains' indices (branch r_i - r_j, the
// force on i, |F_n|, |F_t| after the Coulomb cap, the overlap), then the wall contacts.
// Throws LammpsDumpError if a pair names a grain the grain dump does not have.
std::vector<ContactRecord> lammpsContacts(const LammpsGrains& grains, const LammpsPairs& pairs,
                                          const std::string& pairsPath);

}  // namespace silodem::studies
