#pragma once
// Internal: numbers as text for captions, tables and the report.

#include <string>

namespace silodem::render::detail {

// `significant` digits, %g style; "n/a" for NaN and infinities, so a missing value reads as one.
std::string fmt(double v, int significant = 3);

}  // namespace silodem::render::detail
