#pragma once
// Numbers as text for people (messages, captions, reports): the one formatter of the code.
// Whole numbers below 1e15 are written in full ("3000", not "3e+03"); others with
// `significant` digits in the shortest of fixed and exponent form ("0.000123", "1.5e-07").
// NaN and infinities are written "NaN", "Infinity" and "-Infinity", as JSON tools read them.
#include <string>

namespace silodem::studies {

std::string formatNumber(double v, int significant = 6);

}  // namespace silodem::studies
