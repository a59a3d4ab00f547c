#include "silodem/studies/state_file.h"

#include <cstdint>
#include <cstring>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/strict_json.h"

namespace silodem::studies {

namespace {

constexpr char kMagic[8] = {'S', 'I', 'L', 'O', 'D', 'E', 'M', 1};
// Version 2 added the engine's internal particle order, which a continuation needs to sum forces in the same order; version 1 files still read.
constexpr uint32_t kVersion = 2;

class Writer {
 public:
  template <class T> void pod(const T& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T> void array(const std::vector<T>& v) {
    pod<uint64_t>(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string out;
};

class Reader {
 public:
  Reader(const std::string& b, size_t end, const std::string& what) : bytes(b), end(end), what(what) {}
  template <class T> T pod(const char* field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T> std::vector<T> array(const char* field) {
    const uint64_t n = pod<uint64_t>(field);
    if (n > (end - pos) / sizeof(T)) fail(std::string("array '") + field + "' claims " + std::to_string(n) +
                                          " elements, more than the file holds");
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), bytes.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
    return v;
  }
  void need(size_t n, const char* field) {
    if (end - pos < n) fail(std::string("truncated while reading '") + field + "'");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw StateFileError(what + ": not a valid silodem state file: " + why);
  }
  const std::string& bytes;
  size_t end, pos = 0;
  std::string what;
};

}  // namespace

uint64_t stateChecksum(const char* data, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

std::string encodeState(const EngineState& s, const nlohmann::json& header) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.pod(kVersion);
  const std::string h = header.dump();
  w.pod<uint64_t>(h.size());
  w.out += h;
  const ParticleArrays& p = s.particles;
  w.array(p.pos); w.array(p.vel); w.array(p.omega); w.array(p.force); w.array(p.torque);
  w.array(p.radius); w.array(p.invMass); w.array(p.invInertia); w.array(p.immobile);
  w.array(p.mass); w.array(p.id);
  w.pod(s.time); w.pod(s.programStart); w.pod(s.stepCount); w.pod(s.rebuildCount);
  w.array(s.program.segments());
  w.array(s.buildPos);
  w.array(s.pairSprings);
  w.array(s.sideWallSprings);
  w.array(s.floorSprings);
  w.array(s.order);
  w.pod(stateChecksum(w.out.data(), w.out.size()));
  return w.out;
}

EngineState decodeState(const std::string& bytes, nlohmann::json& header, const std::string& what) {
  if (bytes.size() < sizeof kMagic + sizeof(uint32_t) + sizeof(uint64_t) * 2)
    throw StateFileError(what + ": not a valid silodem state file: too short (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw StateFileError(what + ": not a valid silodem state file: wrong magic bytes");
  const size_t body = bytes.size() - sizeof(uint64_t);
  uint64_t stored;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  if (stored != stateChecksum(bytes.data(), body))
    throw StateFileError(what + ": not a valid silodem state file: checksum mismatch (corrupted or truncated)");
  Reader r(bytes, body, what);
  r.pos = sizeof kMagic;
  const uint32_t version = r.pod<uint32_t>("version");
  if (version < 1 || version > kVersion)
    r.fail("format version " + std::to_string(version) + ", this build reads 1 to " + std::to_string(kVersion));
  const uint64_t hn = r.pod<uint64_t>("header length");
  r.need(hn, "header");
  try {
    header = parseStrictJson(bytes.substr(r.pos, hn));
  } catch (const nlohmann::json::exception& e) {
    r.fail(std::string("header is not JSON: ") + e.what());
  } catch (const JsonStructureError& e) {
    r.fail(std::string("header is not a silodem header: ") + e.what());
  }
  r.pos += hn;
  EngineState s;
  ParticleArrays& p = s.particles;
  p.pos = r.array<Vec3>("pos"); p.vel = r.array<Vec3>("vel"); p.omega = r.array<Vec3>("omega");
  p.force = r.array<Vec3>("force"); p.torque = r.array<Vec3>("torque");
  p.radius = r.array<double>("radius"); p.invMass = r.array<double>("invMass");
  p.invInertia = r.array<double>("invInertia"); p.immobile = r.array<uint8_t>("immobile");
  p.mass = r.array<double>("mass"); p.id = r.array<int64_t>("id");
  s.time = r.pod<double>("time"); s.programStart = r.pod<double>("programStart");
  s.stepCount = r.pod<int64_t>("stepCount"); s.rebuildCount = r.pod<int64_t>("rebuildCount");
  s.program = WallProgram(r.array<WallSegment>("program"));
  s.buildPos = r.array<Vec3>("buildPos");
  s.pairSprings = r.array<EngineState::PairSpring>("pairSprings");
  s.sideWallSprings = r.array<Vec3>("sideWallSprings");
  s.floorSprings = r.array<Vec3>("floorSprings");
  if (version >= 2) {
    s.order = r.array<int32_t>("order");
  }
  if (r.pos != body) r.fail("trailing bytes after the state");
  const size_t n = p.pos.size();
  for (size_t sz : {p.vel.size(), p.omega.size(), p.force.size(), p.torque.size(), p.radius.size(),
                    p.invMass.size(), p.invInertia.size(), p.immobile.size(), p.mass.size(), p.id.size()})
    if (sz != n) r.fail("particle arrays differ in length");
  for (size_t i = 0; i < n; ++i)
    if (!(p.radius[i] > 0) || !(p.mass[i] > 0)) r.fail("particle " + std::to_string(i) + " has a non-positive radius or mass");
  for (const EngineState::PairSpring& ps : s.pairSprings)
    if (ps.i < 0 || ps.j < 0 || static_cast<size_t>(ps.i) >= n || static_cast<size_t>(ps.j) >= n)
      r.fail("a contact spring refers to a particle that does not exist");
  if (!s.buildPos.empty() && s.buildPos.size() != n) r.fail("neighbour positions do not match the particles");
  if (!s.order.empty() && s.order.size() != n) r.fail("the particle order does not match the particles");
  for (int32_t o : s.order)
    if (o < 0 || static_cast<size_t>(o) >= n) r.fail("the particle order refers to a particle that does not exist");
  return s;
}

void saveStateFile(const std::string& path, const EngineState& state, const nlohmann::json& header) {
  writeFileAtomic(path, encodeState(state, header));
}

EngineState loadStateFile(const std::string& path, nlohmann::json& header) {
  std::string bytes;
  try {
    bytes = readFile(path);
  } catch (const std::runtime_error& e) {
    throw StateFileError(e.what());
  }
  return decodeState(bytes, header, path);
}

}  // namespace silodem::studies
