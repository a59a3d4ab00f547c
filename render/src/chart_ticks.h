#pragma once
// Internal: tick positions and labels for linear and log axes.

#include <vtkAxis.h>

namespace silodem::render::detail {

// Tick positions and labels at round steps (1, 2, 2.5, 5 x 10^k) inside [lo, hi], as many as
// fit along `pixels` at this font size. For linear axes.
void niceTicks(vtkAxis* axis, double lo, double hi, double pixels, int font, bool horizontal);

// Log axes: a tick and grid line at every 1..9 x 10^k inside [lo, hi], labels at 1, 2 and 5 x
// 10^k while they fit along `pixels` at this font size, else at every (second, third, ...) decade.
// Plain numbers ("0.05", "200") when every label lies in [1e-3, 1e4], else powers of ten.
// Nothing below `from`, and no label just above it (where the caller labels `from` itself).
void logTicks(vtkAxis* axis, double lo, double hi, double pixels, int font, bool horizontal, double from = 0.0);

}  // namespace silodem::render::detail
