#include "snapshot_csv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include "silodem/render/render_error.h"

namespace silodem::render::detail {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r' && c != '"') {
      cell.push_back(c);
    }
  }
  out.push_back(cell);
  for (auto& s : out) {  // trim
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

bool parse(const std::string& s, double& v) {
  if (s.empty()) return false;
  if (s == "true" || s == "True") {
    v = 1.0;
    return true;
  }
  if (s == "false" || s == "False") {
    v = 0.0;
    return true;
  }
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

}  // namespace

ParticleTable readParticleCsv(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw RenderError("cannot open particle file " + csv.string());
  std::string line;
  std::map<std::string, std::size_t> column;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto names = splitCsv(line);
    for (std::size_t i = 0; i < names.size(); ++i) column[names[i]] = i;
    break;
  }
  for (const char* need : {"x", "y", "z", "radius"})
    if (!column.count(need))
      throw RenderError(csv.string() + ": no column '" + need + "' in the header");
  const std::size_t cx = column["x"], cy = column["y"], cz = column["z"], cr = column["radius"];
  const bool hasImmobile = column.count("immobile"), hasZ0 = column.count("z_initial");
  const std::size_t ci = hasImmobile ? column["immobile"] : 0, c0 = hasZ0 ? column["z_initial"] : 0;

  ParticleTable t;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = splitCsv(line);
    double x, y, z, r, imm = 0.0, z0 = 0.0;
    auto get = [&](std::size_t c, double& v) { return c < cells.size() && parse(cells[c], v); };
    if (!get(cx, x) || !get(cy, y) || !get(cz, z) || !get(cr, r)) {
      ++t.skippedRows;
      continue;
    }
    if (!hasImmobile || !get(ci, imm)) imm = 0.0;
    if (!hasZ0 || !get(c0, z0)) z0 = z;
    t.x.push_back(x);
    t.y.push_back(y);
    t.z.push_back(z);
    t.radius.push_back(r);
    t.immobile.push_back(imm != 0.0 ? 1 : 0);
    t.zInitial.push_back(z0);
  }
  return t;
}

}  // namespace silodem::render::detail
