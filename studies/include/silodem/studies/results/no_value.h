#pragma once
// The value of a number that could not be measured: NaN in memory, null in JSON.
#include <limits>

namespace silodem::studies {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

}  // namespace silodem::studies
