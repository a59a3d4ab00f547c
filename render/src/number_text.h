#pragma once
// Internal: numbers as text for captions, tables, the report and axis ticks.

#include <string>
#include <vector>

namespace silodem::render::detail {

// studies::formatNumber (one formatter for the whole code), with "n/a" for NaN and infinities so
// that a missing value reads as one in a figure.
std::string fmt(double v, int significant = 3);

// Labels of linear-axis ticks `step` apart: the fewest digits at which every label reads back
// as its tick (to a thousandth of the step), so a tick at 2.5 reads "2.5" and not "2", and no
// two ticks read the same. Fixed point ("0.25", "1500") unless the ticks reach 1e5 or the
// step is under 1e-4, then %g ("1.25e+05"). Values within 1e-9 steps of 0 read "0", never "-0".
std::vector<std::string> tickLabels(const std::vector<double>& ticks, double step);

}  // namespace silodem::render::detail
