// The checkpoint reader on arbitrary bytes, as read and with every checksum fixed up: it must
// throw StateFileError or return a checkpoint whose header has what resume needs; the config
// inside is then read and validated as `silodem resume` does (ConfigError or StateFileError
// on refusal).
#include <cstddef>
#include <cstdint>
#include <string>

#include "checksums.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/study.h"

using namespace silodem;
using namespace silodem::studies;

namespace {

void read(const std::string& bytes) {
  try {
    const CheckpointData d = decodeCheckpoint(bytes, "fuzz");
    if (!d.header["study"].is_object() || !d.header["phase"]["tag"].is_string()) __builtin_trap();
    try {
      checkpointConfig(d, "fuzz");
    } catch (const ConfigError&) {
    }
    // Lossless numbers are read back from phase data the same way.
    for (const auto& [key, value] : d.header["phase"].items())
      if (value.is_array())
        for (const auto& number : value) {
          try {
            readExactNumber(number);
          } catch (const StateFileError&) {
          }
        }
  } catch (const StateFileError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  read(bytes);
  silodem::fuzz::fixCheckpointChecksums(bytes);
  read(bytes);
  return 0;
}
