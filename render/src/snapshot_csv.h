#pragma once
// Internal: a snapshot's files read into arrays: the particle CSV (header
// `id,x,y,z,radius,immobile,z_initial` and, since the VTK output, the velocities `vx..wz` and the
// stress tensor `s_xx..s_yz`; any column order) and the contact CSV beside it
// (`<stem>_contacts.csv`). Rows that do not parse are skipped; missing optional columns are
// filled (immobile 0, z_initial = z, id = row number) or left empty (motion, stress).

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace silodem::render::detail {

struct ParticleTable {
  std::vector<double> x, y, z, radius, zInitial;
  std::vector<int> immobile;
  std::vector<int64_t> id;
  // Empty where the file has no such columns (files written before they existed).
  std::array<std::vector<double>, 3> velocity, angularVelocity;
  std::array<std::vector<double>, 6> stress;  // xx, yy, zz, xy, xz, yz
  std::size_t skippedRows = 0;
  std::size_t size() const { return x.size(); }
};

// Throws RenderError if the file cannot be opened or lacks x, y, z or radius.
ParticleTable readParticleCsv(const std::filesystem::path& csv);

struct ContactTable {
  std::vector<int64_t> idI, idJ;  // idJ -1 for a wall
  std::vector<std::string> kind;  // "pair", "side-wall", "floor"
  std::array<std::vector<double>, 3> from, to, force;
  std::vector<double> fn, ft, zeta, overlap;
  std::size_t skippedRows = 0;
  std::size_t size() const { return idI.size(); }
};

// Throws RenderError if the file cannot be opened or lacks a column.
ContactTable readContactCsv(const std::filesystem::path& csv);

}  // namespace silodem::render::detail
