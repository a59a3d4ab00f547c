#pragma once
// Internal: a snapshot's particle CSV (header `id,x,y,z,radius,immobile,z_initial`, any column
// order) read into arrays. Rows that do not parse are skipped; missing optional columns are
// filled (immobile 0, z_initial = z).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace silodem::render::detail {

struct ParticleTable {
  std::vector<double> x, y, z, radius, zInitial;
  std::vector<int> immobile;
  std::size_t skippedRows = 0;
  std::size_t size() const { return x.size(); }
};

// Throws RenderError if the file cannot be opened or lacks x, y, z or radius.
ParticleTable readParticleCsv(const std::filesystem::path& csv);

}  // namespace silodem::render::detail
