#pragma once
// Random mutations almost never keep a file's FNV-1a checksum right, so a fuzzer fed raw bytes
// would only ever test the checksum. The targets also try each input with its checksums
// recomputed, which lets mutations reach the parsing behind them.
#include <cstdint>
#include <cstring>
#include <string>

#include "silodem/studies/state_file.h"

namespace silodem::fuzz {

// The last 8 bytes become the checksum of those before them (state files, checkpoints).
inline void fixTrailingChecksum(std::string& b) {
  if (b.size() < 8) return;
  const uint64_t h = studies::stateChecksum(b.data(), b.size() - 8);
  std::memcpy(&b[b.size() - 8], &h, 8);
}

// A checkpoint: each embedded state file's checksum, then the outer one. Layout as in
// studies/include/silodem/studies/checkpoint.h: magic(8) format(4) count(4) {len(8) bytes}*.
inline void fixCheckpointChecksums(std::string& b) {
  size_t pos = 16;
  if (b.size() < pos + 8) return;
  uint32_t count;
  std::memcpy(&count, b.data() + 12, 4);
  for (uint32_t k = 0; k < count && k < 64; ++k) {
    uint64_t n;
    if (b.size() - 8 - pos < 8) break;
    std::memcpy(&n, b.data() + pos, 8);
    pos += 8;
    if (n > b.size() - 8 - pos) break;
    std::string blob = b.substr(pos, n);
    fixTrailingChecksum(blob);
    b.replace(pos, n, blob);
    pos += n;
  }
  fixTrailingChecksum(b);
}

}  // namespace silodem::fuzz
