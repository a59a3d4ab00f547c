#pragma once
// Internal: a text file (a page, a .pvd collection) written atomically through the results'
// writer (silodem/studies/atomic_file.h: temporary file, fsync, rename), its failure as the
// RenderError that render's callers expect.
#include <filesystem>
#include <string>

namespace silodem::render::detail {

// Throws RenderError when it cannot write or rename.
void writeTextAtomic(const std::string& text, const std::filesystem::path& file);

}  // namespace silodem::render::detail
