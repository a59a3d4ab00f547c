#pragma once
// Results are never half-written: write to a temp file beside the target, fsync, rename.
#include <string>

namespace silodem::studies {

// Throws std::runtime_error naming the path and the system error.
void writeFileAtomic(const std::string& path, const std::string& bytes);
std::string readFile(const std::string& path);

}  // namespace silodem::studies
