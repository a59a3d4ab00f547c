#pragma once
// Internal: a text file (a page, a .pvd collection) written atomically: a temporary file
// beside it, then a rename, so that a reader never sees half a file.
#include <filesystem>
#include <string>

namespace silodem::render::detail {

// Throws RenderError when it cannot write or rename.
void writeTextAtomic(const std::string& text, const std::filesystem::path& file);

}  // namespace silodem::render::detail
