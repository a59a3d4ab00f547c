// The packing/state file reader on arbitrary bytes, as read and with its checksum fixed up.
// It must either return a state whose arrays agree with each other or throw StateFileError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "checksums.h"
#include "silodem/studies/state_file.h"

using namespace silodem;
using namespace silodem::studies;

namespace {

void read(const std::string& bytes) {
  nlohmann::json header;
  try {
    const EngineState s = decodeState(bytes, header, "fuzz");
    const size_t n = s.particles.size();
    if (s.particles.vel.size() != n || s.particles.id.size() != n) __builtin_trap();
    for (const auto& p : s.pairSprings)
      if (p.i < 0 || p.j < 0 || static_cast<size_t>(p.i) >= n || static_cast<size_t>(p.j) >= n) __builtin_trap();
    // What the reader accepted must write out and read back.
    nlohmann::json again;
    if (decodeState(encodeState(s, header), again, "fuzz re-encoded").particles.size() != n) __builtin_trap();
  } catch (const StateFileError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  read(bytes);
  silodem::fuzz::fixTrailingChecksum(bytes);
  read(bytes);
  return 0;
}
