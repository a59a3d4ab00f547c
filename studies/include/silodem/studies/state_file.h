#pragma once
// Binary files of a complete engine state plus a JSON header: the packing file shared by all
// wall runs, and the run checkpoints. Layout: magic "SILODEM\1", format version, JSON header,
// the state's arrays, and an FNV-1a 64 checksum of everything before it. The reader checks
// every length against the bytes left, so a truncated or corrupted file is refused with a
// clear message instead of being half-read.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/engine/simulation.h"

namespace silodem::studies {

struct StateFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// FNV-1a 64 of the bytes: the one checksum of the code. It closes state and checkpoint files
// and names configs and packings (study.h configHash, packingFile).
uint64_t stateChecksum(const char* data, size_t n);

std::string encodeState(const EngineState& state, const nlohmann::json& header);
// Throws StateFileError naming `what` (usually the path) and the defect.
EngineState decodeState(const std::string& bytes, nlohmann::json& header, const std::string& what);

void saveStateFile(const std::string& path, const EngineState& state, const nlohmann::json& header);
EngineState loadStateFile(const std::string& path, nlohmann::json& header);

}  // namespace silodem::studies
