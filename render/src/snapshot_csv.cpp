#include "snapshot_csv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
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

namespace {

// The header's columns by name; the stream is left at the first data row.
std::map<std::string, std::size_t> readHeader(std::istream& in) {
  std::map<std::string, std::size_t> column;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto names = splitCsv(line);
    for (std::size_t i = 0; i < names.size(); ++i) column[names[i]] = i;
    break;
  }
  return column;
}

// The columns of `names` when the header has all of them, else none.
std::vector<std::size_t> allOf(const std::map<std::string, std::size_t>& column, std::initializer_list<const char*> names) {
  std::vector<std::size_t> out;
  for (const char* n : names) {
    const auto it = column.find(n);
    if (it == column.end()) return {};
    out.push_back(it->second);
  }
  return out;
}

}  // namespace

ParticleTable readParticleCsv(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw RenderError("cannot open particle file " + csv.string());
  std::map<std::string, std::size_t> column = readHeader(in);
  for (const char* need : {"x", "y", "z", "radius"})
    if (!column.count(need))
      throw RenderError(csv.string() + ": no column '" + need + "' in the header");
  const std::size_t cx = column["x"], cy = column["y"], cz = column["z"], cr = column["radius"];
  const bool hasImmobile = column.count("immobile"), hasZ0 = column.count("z_initial"), hasId = column.count("id");
  const std::size_t ci = hasImmobile ? column["immobile"] : 0, c0 = hasZ0 ? column["z_initial"] : 0,
                    cid = hasId ? column["id"] : 0;
  const std::vector<std::size_t> motion = allOf(column, {"vx", "vy", "vz", "wx", "wy", "wz"});
  const std::vector<std::size_t> stress = allOf(column, {"s_xx", "s_yy", "s_zz", "s_xy", "s_xz", "s_yz"});

  ParticleTable t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = splitCsv(line);
    double x, y, z, r, imm = 0.0, z0 = 0.0, id = 0.0;
    auto get = [&](std::size_t c, double& v) { return c < cells.size() && parse(cells[c], v); };
    if (!get(cx, x) || !get(cy, y) || !get(cz, z) || !get(cr, r)) {
      ++t.skippedRows;
      continue;
    }
    if (!hasImmobile || !get(ci, imm)) imm = 0.0;
    if (!hasZ0 || !get(c0, z0)) z0 = z;
    if (!hasId || !get(cid, id)) id = static_cast<double>(t.size());
    t.x.push_back(x);
    t.y.push_back(y);
    t.z.push_back(z);
    t.radius.push_back(r);
    t.immobile.push_back(imm != 0.0 ? 1 : 0);
    t.zInitial.push_back(z0);
    t.id.push_back(static_cast<int64_t>(id));
    double v = 0.0;
    for (std::size_t k = 0; k < motion.size(); ++k)
      (k < 3 ? t.velocity[k] : t.angularVelocity[k - 3]).push_back(get(motion[k], v) ? v : std::nan(""));
    for (std::size_t k = 0; k < stress.size(); ++k) t.stress[k].push_back(get(stress[k], v) ? v : std::nan(""));
  }
  return t;
}

ContactTable readContactCsv(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw RenderError("cannot open contact file " + csv.string());
  const std::map<std::string, std::size_t> column = readHeader(in);
  const std::vector<std::size_t> c = allOf(column, {"id_i", "id_j", "kind", "x_i", "y_i", "z_i", "x_j", "y_j", "z_j",
                                                    "fx", "fy", "fz", "fn", "ft", "zeta", "overlap"});
  if (c.empty()) throw RenderError(csv.string() + ": the header lacks a column of id_i,id_j,kind,x_i..z_j,fx..fz,fn,ft,zeta,overlap");
  ContactTable t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = splitCsv(line);
    // strtod reads the "nan" that printf writes for the zeta of a contact without force.
    double v[16] = {};
    bool ok = c[2] < cells.size();
    for (std::size_t k = 0; ok && k < 16; ++k)
      if (k != 2) ok = c[k] < cells.size() && parse(cells[c[k]], v[k]);  // the kind is a word
    if (!ok) {
      ++t.skippedRows;
      continue;
    }
    t.idI.push_back(static_cast<int64_t>(v[0]));
    t.idJ.push_back(static_cast<int64_t>(v[1]));
    t.kind.push_back(cells[c[2]]);
    for (int a = 0; a < 3; ++a) {
      t.from[a].push_back(v[3 + a]);
      t.to[a].push_back(v[6 + a]);
      t.force[a].push_back(v[9 + a]);
    }
    t.fn.push_back(v[12]);
    t.ft.push_back(v[13]);
    t.zeta.push_back(v[14]);
    t.overlap.push_back(v[15]);
  }
  return t;
}

}  // namespace silodem::render::detail
