#pragma once
// Numbers as text for people (messages, captions, reports): the one formatter of the code.
// Whole numbers below 1e15 are written in full ("3000", not "3e+03"); others with
// `significant` digits in the shortest of fixed and exponent form ("0.000123", "1.5e-07").
// NaN and infinities are written "NaN", "Infinity" and "-Infinity", as JSON tools read them.
#include <string>

namespace silodem::studies {

std::string formatNumber(double v, int significant = 6);

// A value with its uncertainty, the digits set by the uncertainty: the error to two
// significant digits and the value to the same decimal place ("18.35 +- 0.10",
// "0.601830 +- 0.000041", "470 +- 38"). Without a finite error, the value to `significant`
// digits alone. `plusMinus` is the separator (" +- " in JSON, " \u00b1 " on a page).
std::string formatWithError(double value, double error, const std::string& plusMinus = " +- ",
                            int significant = 4);

// A large count or rate for people, three significant digits with a short exponent: "1.35e7",
// "9.72e9"; below 1e4 as formatNumber writes it.
std::string formatRate(double v);

// A wall-clock duration for people: "42 s", "5 min 21 s", "2 h 07 min".
std::string formatDuration(double seconds);

}  // namespace silodem::studies
