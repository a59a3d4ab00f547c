#pragma once
// The one exception type of render/: a figure that could not be drawn, or was drawn wrong.

#include <stdexcept>
#include <string>

namespace silodem::render {

// Thrown when a figure cannot be produced or its pixels fail the sanity checks (black, uniform,
// empty). The message names the file and what went wrong, so a caller can log and go on.
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace silodem::render
