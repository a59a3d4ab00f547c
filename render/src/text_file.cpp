#include "text_file.h"

#include "silodem/render/render_error.h"
#include "silodem/studies/atomic_file.h"

namespace silodem::render::detail {

void writeTextAtomic(const std::string& text, const std::filesystem::path& file) {
  try {
    studies::writeFileAtomic(file.string(), text);
  } catch (const std::exception& e) {
    throw RenderError(e.what());
  }
}

}  // namespace silodem::render::detail
