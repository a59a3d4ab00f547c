#include "silodem/studies/checkpoint.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/run_control.h"

namespace silodem::studies {

namespace {

constexpr char kMagic[8] = {'S', 'I', 'L', 'O', 'D', 'E', 'M', 'C'};
constexpr uint32_t kFormat = 1;
constexpr uint32_t kMaxStates = 64;

template <class T> void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

[[noreturn]] void bad(const std::string& what, const std::string& why) {
  throw StateFileError(what + ": not a valid silodem checkpoint: " + why);
}

// Test hook for crash recovery: SILODEM_TEST_CRASH_AFTER_CHECKPOINT=TAG:K ends the process
// abruptly (as SIGKILL would, without unwinding or flushing anything) right after the K-th
// checkpoint of phase TAG was written. Lets tests stop a run at a chosen point exactly.
void crashHook(const std::string& tag) {
  static const char* spec = std::getenv("SILODEM_TEST_CRASH_AFTER_CHECKPOINT");
  if (!spec) return;
  static std::atomic<int> count{0};  // replicas side by side checkpoint from several threads
  const std::string s = spec;
  const size_t colon = s.find(':');
  if (colon == std::string::npos || s.substr(0, colon) != tag) return;
  if (++count == std::atoi(s.c_str() + colon + 1)) std::_Exit(137);
}

}  // namespace

// ---- File format -----------------------------------------------------------------------------

std::string encodeCheckpoint(const CheckpointData& d) {
  std::string out(kMagic, sizeof kMagic);
  put(out, kFormat);
  put(out, static_cast<uint32_t>(1 + d.kept.size()));
  auto blob = [&](const EngineState& s, const nlohmann::json& h) {
    const std::string b = encodeState(s, h);
    put(out, static_cast<uint64_t>(b.size()));
    out += b;
  };
  blob(d.state, d.header);
  for (size_t k = 0; k < d.kept.size(); ++k) blob(d.kept[k], {{"kind", "kept"}, {"index", k}});
  put(out, stateChecksum(out.data(), out.size()));
  return out;
}

CheckpointData decodeCheckpoint(const std::string& bytes, const std::string& what) {
  constexpr size_t head = sizeof kMagic + 2 * sizeof(uint32_t);
  if (bytes.size() < head + sizeof(uint64_t))
    bad(what, "too short (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    // A packing file is a state file: say so, it is the likely mix-up.
    if (bytes.compare(0, 7, "SILODEM") == 0) bad(what, "it is a packing/state file, not a checkpoint");
    bad(what, "wrong magic bytes");
  }
  const size_t body = bytes.size() - sizeof(uint64_t);
  uint64_t stored;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  if (stored != stateChecksum(bytes.data(), body)) bad(what, "checksum mismatch (corrupted or truncated)");
  uint32_t format, count;
  std::memcpy(&format, bytes.data() + sizeof kMagic, sizeof format);
  std::memcpy(&count, bytes.data() + sizeof kMagic + sizeof format, sizeof count);
  if (format != kFormat)
    bad(what, "format version " + std::to_string(format) + ", this build reads " + std::to_string(kFormat));
  if (count < 1 || count > kMaxStates) bad(what, "it claims " + std::to_string(count) + " states");
  CheckpointData d;
  size_t pos = head;
  for (uint32_t k = 0; k < count; ++k) {
    uint64_t n;
    if (body - pos < sizeof n) bad(what, "truncated before state " + std::to_string(k));
    std::memcpy(&n, bytes.data() + pos, sizeof n);
    pos += sizeof n;
    if (n > body - pos) bad(what, "state " + std::to_string(k) + " claims more bytes than the file holds");
    nlohmann::json h;
    EngineState s = decodeState(bytes.substr(pos, n), h, what + " (state " + std::to_string(k) + ")");
    pos += n;
    if (k == 0) {
      d.header = std::move(h);
      d.state = std::move(s);
    } else {
      d.kept.push_back(std::move(s));
    }
  }
  if (pos != body) bad(what, "trailing bytes after the states");
  const nlohmann::json& h = d.header;
  if (!h.is_object() || !h.contains("kind") || h["kind"] != "checkpoint")
    bad(what, "its header is not a checkpoint's (kind \"" +
                  (h.is_object() && h.contains("kind") ? h["kind"].dump() : std::string("?")) + "\")");
  if (!h.contains("format") || h["format"] != 1) bad(what, "unknown header format");
  if (!h.contains("study") || !h["study"].is_object()) bad(what, "the header has no study progress");
  if (!h.contains("phase") || !h["phase"].is_object() || !h["phase"].contains("tag") ||
      !h["phase"]["tag"].is_string())
    bad(what, "the header has no phase");
  return d;
}

void saveCheckpointFile(const std::string& path, const CheckpointData& data) {
  writeFileAtomic(path, encodeCheckpoint(data));
}

CheckpointData loadCheckpointFile(const std::string& path) {
  std::string bytes;
  try {
    bytes = readFile(path);
  } catch (const std::runtime_error& e) {
    throw StateFileError(e.what());
  }
  return decodeCheckpoint(bytes, path);
}

// ---- Checkpointer ----------------------------------------------------------------------------

Checkpointer::Checkpointer(std::string path, double interval, std::function<bool()> stop)
    : path_(std::move(path)), interval_(interval), stop_(std::move(stop)), lastWrite_(nowSeconds()) {}

bool Checkpointer::stopRequested() const { return stop_ && stop_(); }

bool Checkpointer::due() const { return stopRequested() || nowSeconds() - lastWrite_ >= interval_; }

void Checkpointer::write(const nlohmann::json& phase, const EngineState& state,
                         const std::vector<const EngineState*>& kept) {
  if (beforeWrite) beforeWrite(study);
  CheckpointData d;
  d.header = {{"kind", "checkpoint"}, {"format", 1}, {"study", study}, {"phase", phase}};
  d.state = state;
  for (const EngineState* k : kept) d.kept.push_back(*k);
  saveCheckpointFile(path_, d);
  lastWrite_ = nowSeconds();
  ++written_;
  const std::string tag = phase.at("tag").get<std::string>();
  last_ = "phase " + tag + (state.particles.size() ? ", step " + std::to_string(state.stepCount) : "");
  crashHook(tag);
  if (stopRequested()) throw StopRequested("checkpoint written to " + path_ + " (" + last_ + ")");
}

void Checkpointer::write(const nlohmann::json& phase) { write(phase, EngineState{}); }

// ---- Lossless numbers ------------------------------------------------------------------------

nlohmann::json exactNumber(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  return v;  // nlohmann writes the shortest text that reads back to the same double
}

double readExactNumber(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  if (j == "NaN") return std::nan("");
  if (j == "Infinity") return HUGE_VAL;
  if (j == "-Infinity") return -HUGE_VAL;
  throw StateFileError("checkpoint: expected a number, found " + j.dump().substr(0, 40));
}


// ---- Checks ----------------------------------------------------------------------------------

double kineticEnergyLimit(double zTop, double speed) { return 10 * (std::max(zTop, 0.0) + 1 + 0.5 * speed * speed); }

void checkKineticEnergy(const Simulation& sim, double limit, const std::string& where) {
  const ParticleArrays& p = sim.particles();
  double sum = 0, worst = -1;
  int64_t mobile = 0, who = -1;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.immobile[i]) continue;
    const double e = 0.5 * p.mass[i] * norm2(p.vel[i]) + 0.5 / p.invInertia[i] * norm2(p.omega[i]);
    sum += e;
    ++mobile;
    if (!(e <= worst)) { worst = e; who = p.id[i]; }  // NaN counts as the worst
  }
  if (mobile == 0) return;
  const double perGrain = sum / static_cast<double>(mobile);
  if (perGrain <= limit) return;
  std::ostringstream m;
  m << where << ": numerical failure at step " << sim.stepCount()
    << ": kinetic energy blew up: kinetic energy per grain = " << perGrain << " mgd (limit " << limit
    << " mgd = 10 (z_top + 1 + v^2/2)); fastest particle " << who << " has " << worst << " mgd";
  throw NumericalFailure(m.str());
}

}  // namespace silodem::studies
