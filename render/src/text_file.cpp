#include "text_file.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "silodem/render/render_error.h"

namespace silodem::render::detail {

void writeTextAtomic(const std::string& text, const std::filesystem::path& file) {
  const auto tmp = file.parent_path() / ("." + file.filename().string() + ".tmp-" + std::to_string(::getpid()));
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();  // a failure to flush the last buffer shows only here
    if (out.fail()) {
      std::filesystem::remove(tmp, ec);
      throw RenderError("cannot write " + tmp.string());
    }
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RenderError("cannot rename " + file.string() + " into place: " + ec.message());
  }
}

}  // namespace silodem::render::detail
