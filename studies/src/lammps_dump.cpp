#include "silodem/studies/lammps_dump.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace silodem::studies {

namespace {

// A dump of one step: its ITEM sections, the body's column names and rows of numbers.
struct DumpTable {
  int64_t step = 0;
  std::map<std::string, size_t> column;
  std::vector<std::vector<double>> rows;
};

[[noreturn]] void fail(const std::string& path, size_t line, const std::string& what) {
  throw LammpsDumpError(path + (line ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

double parseNumber(const std::string& token, const std::string& path, size_t line) {
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (token.empty() || end != token.c_str() + token.size() || !std::isfinite(v))
    fail(path, line, "\"" + token + "\" is not a finite number");
  return v;
}

// `body` is "ATOMS" for a custom dump and "ENTRIES" for a local one; `count` the item that
// says how many rows follow.
DumpTable readTable(const std::string& path, const std::string& body, const std::string& count) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot be read (missing?)");
  DumpTable t;
  std::string line;
  size_t lineNo = 0;
  auto next = [&](const std::string& what) {
    if (!std::getline(in, line)) fail(path, lineNo, "ends before " + what);
    ++lineNo;
  };
  next("ITEM: TIMESTEP");
  if (line != "ITEM: TIMESTEP") fail(path, lineNo, "not a LAMMPS dump (no \"ITEM: TIMESTEP\")");
  next("the step");
  t.step = static_cast<int64_t>(parseNumber(line, path, lineNo));
  next("ITEM: NUMBER OF " + count);
  if (line != "ITEM: NUMBER OF " + count) fail(path, lineNo, "expected \"ITEM: NUMBER OF " + count + "\"");
  next("the count");
  const double n = parseNumber(line, path, lineNo);
  if (n < 0 || n > 1e9 || n != std::floor(n)) fail(path, lineNo, "row count " + line + " out of range");
  next("ITEM: BOX BOUNDS");
  if (line.rfind("ITEM: BOX BOUNDS", 0) != 0) fail(path, lineNo, "expected \"ITEM: BOX BOUNDS\"");
  for (int k = 0; k < 3; ++k) next("the box");
  next("ITEM: " + body);
  const std::string head = "ITEM: " + body + " ";
  if (line.rfind(head, 0) != 0) fail(path, lineNo, "expected \"" + head + "...\"");
  {
    std::istringstream names(line.substr(head.size()));
    std::string name;
    while (names >> name) t.column.emplace(name, t.column.size());
  }
  const size_t width = t.column.size();
  t.rows.reserve(static_cast<size_t>(n));
  for (size_t r = 0; r < static_cast<size_t>(n); ++r) {
    next("all its rows (truncated?)");
    std::istringstream s(line);
    std::vector<double> row;
    row.reserve(width);
    std::string token;
    while (s >> token) row.push_back(parseNumber(token, path, lineNo));
    if (row.size() != width)
      fail(path, lineNo, std::to_string(row.size()) + " values, the header names " + std::to_string(width));
    t.rows.push_back(std::move(row));
  }
  return t;
}

// An atom id as LAMMPS writes it: a positive integer (checked before any cast).
int64_t atomId(double v, const std::string& path) {
  if (!(v >= 1 && v <= 9e15) || v != std::floor(v)) fail(path, 0, "atom id " + std::to_string(v) + " is not a positive integer");
  return static_cast<int64_t>(v);
}

size_t columnOf(const DumpTable& t, const std::string& name, const std::string& path) {
  auto it = t.column.find(name);
  if (it == t.column.end()) fail(path, 0, "has no column " + name + " (not written by silodem's export?)");
  return it->second;
}

}  // namespace

LammpsGrains readLammpsGrains(const std::string& path) {
  const DumpTable t = readTable(path, "ATOMS", "ATOMS");
  const char* names[] = {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"};
  std::vector<size_t> c;
  for (const char* n : names) c.push_back(columnOf(t, n, path));
  std::vector<size_t> side, floor;
  for (int k = 1; k <= 7; ++k) {
    side.push_back(columnOf(t, "f_side[" + std::to_string(k) + "]", path));
    floor.push_back(columnOf(t, "f_floor[" + std::to_string(k) + "]", path));
  }
  // Rows in silodem id order (LAMMPS writes them in its own order, by rank).
  std::vector<size_t> order(t.rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return t.rows[a][c[0]] < t.rows[b][c[0]]; });
  LammpsGrains g;
  g.step = t.step;
  ParticleArrays& p = g.particles;
  for (size_t k = 0; k < order.size(); ++k) {
    const std::vector<double>& r = t.rows[order[k]];
    const int64_t id = atomId(r[c[0]], path) - 1;
    if (!p.id.empty() && p.id.back() == id) fail(path, 0, "atom id " + std::to_string(id + 1) + " appears twice");
    if (r[c[1]] != 1 && r[c[1]] != 2)
      fail(path, 0, "atom " + std::to_string(id + 1) + " has type " + std::to_string(r[c[1]]) + " (1 mobile, 2 base)");
    const int type = static_cast<int>(r[c[1]]);
    const double a = r[c[2]], m = r[c[3]];
    if (!(a > 0) || !(m > 0)) fail(path, 0, "atom " + std::to_string(id + 1) + " has a radius or mass that is not positive");
    const bool immobile = type == 2;
    p.id.push_back(id);
    p.immobile.push_back(immobile ? 1 : 0);
    p.radius.push_back(a);
    p.mass.push_back(m);
    p.invMass.push_back(immobile ? 0.0 : 1.0 / m);
    p.invInertia.push_back(immobile ? 0.0 : 1.0 / (0.4 * m * a * a));
    p.pos.push_back({r[c[4]], r[c[5]], r[c[6]]});
    p.vel.push_back({r[c[7]], r[c[8]], r[c[9]]});
    p.omega.push_back({r[c[10]], r[c[11]], r[c[12]]});
    p.force.push_back({});
    p.torque.push_back({});
    // A wall fix's array: touching flag, the force on the grain, the contact point on the wall.
    for (const auto& [cols, kind] : {std::pair{&side, ContactKind::SideWall}, std::pair{&floor, ContactKind::Floor}}) {
      const std::vector<size_t>& w = *cols;
      if (r[w[0]] == 0) continue;
      const Vec3 f{r[w[1]], r[w[2]], r[w[3]]}, point{r[w[4]], r[w[5]], r[w[6]]};
      const Vec3 branch = p.pos.back() - point;
      const double len = norm(branch);
      if (!(len > 0)) fail(path, 0, "atom " + std::to_string(id + 1) + " has its wall contact point at its centre");
      const Vec3 n = (1.0 / len) * branch;
      const double fnSigned = dot(f, n);
      const Vec3 ft = f - fnSigned * n;
      g.wallContacts.push_back({kind, static_cast<int32_t>(k), -1, branch, f, std::fabs(fnSigned), norm(ft), a - len});
    }
  }
  return g;
}

LammpsPairs readLammpsPairs(const std::string& path) {
  const DumpTable t = readTable(path, "ENTRIES", "ENTRIES");
  const char* names[] = {"c_pp[1]", "c_pp[2]", "c_pl[1]", "c_pl[3]", "c_pl[4]", "c_pl[5]", "c_pl[6]", "c_pl[7]", "c_pl[8]", "c_pl[9]"};
  std::vector<size_t> c;
  for (const char* n : names) c.push_back(columnOf(t, n, path));
  LammpsPairs p;
  p.step = t.step;
  for (const std::vector<double>& r : t.rows) {
    p.idI.push_back(atomId(r[c[0]], path) - 1);
    p.idJ.push_back(atomId(r[c[1]], path) - 1);
    p.distance.push_back(r[c[2]]);
    p.normalForce.push_back({r[c[3]], r[c[4]], r[c[5]]});
    p.tangentialForce.push_back({r[c[6]], r[c[7]], r[c[8]]});
    p.ft.push_back(r[c[9]]);
  }
  return p;
}

std::vector<ContactRecord> lammpsContacts(const LammpsGrains& grains, const LammpsPairs& pairs,
                                          const std::string& pairsPath) {
  const ParticleArrays& p = grains.particles;
  std::unordered_map<int64_t, int32_t> index;
  for (size_t k = 0; k < p.size(); ++k) index.emplace(p.id[k], static_cast<int32_t>(k));
  std::vector<ContactRecord> out;
  out.reserve(pairs.idI.size() + grains.wallContacts.size());
  for (size_t e = 0; e < pairs.idI.size(); ++e) {
    auto a = index.find(pairs.idI[e]), b = index.find(pairs.idJ[e]);
    if (a == index.end() || b == index.end())
      fail(pairsPath, 0, "pair " + std::to_string(e + 1) + " names atom " +
                             std::to_string((a == index.end() ? pairs.idI[e] : pairs.idJ[e]) + 1) +
                             ", which the grain dump of step " + std::to_string(grains.step) + " does not have");
    const int32_t i = a->second, j = b->second;
    const Vec3 branch = p.pos[i] - p.pos[j];
    out.push_back({ContactKind::Pair, i, j, branch, pairs.normalForce[e] + pairs.tangentialForce[e],
                   norm(pairs.normalForce[e]), pairs.ft[e], p.radius[i] + p.radius[j] - pairs.distance[e]});
  }
  out.insert(out.end(), grains.wallContacts.begin(), grains.wallContacts.end());
  return out;
}

}  // namespace silodem::studies
