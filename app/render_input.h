#pragma once
// What `silodem render` reads, checked before it draws: the renderer itself skips what it
// cannot use (it must work on old runs), so a damaged folder once rendered to exit 0 with
// figures silently missing. Here a damaged or missing input is refused, naming the file.
#include <stdexcept>
#include <string>

namespace silodem::app {

struct RenderInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws RenderInputError: dir is not a folder; result.json is missing, not strict JSON, not
// an object, or lacks the study, config or a well-formed packing and runs; a snapshot CSV it
// names is missing, has no x, y, z, radius columns, holds a cell that is not a finite number,
// a row of the wrong width, or another number of rows than the packing's grains.
void checkRenderInput(const std::string& dir);

}  // namespace silodem::app
