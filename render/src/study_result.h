#pragma once
// Internal: result.json (studies/SCHEMA.md) read for the figures: the sweep and pour studies'
// through the typed results of studies/ (silodem_results), and small lenient accessors for
// the pieces that are read as plain JSON (the tradeoff's).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "silodem/studies/json_units.h"
#include "silodem/studies/results/study_result.h"

namespace silodem::render::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// result.json as JSON. Throws RenderError when the file is missing or not a JSON object.
nlohmann::json readResultJson(const std::filesystem::path& resultJson);

// The sweep and pour studies' result through their one reader (results/study_result.h).
// Throws RenderError naming `file` and the defect: another schema version, a missing piece.
studies::StudyResult studyResultFrom(const nlohmann::json& result, const std::filesystem::path& file);

// j[key], or null when j is not an object or has no such key.
const nlohmann::json& member(const nlohmann::json& j, const char* key);
// A string, or a number as its JSON text; anything else gives "".
std::string text(const nlohmann::json& j);
// Quantity-or-number: {"value": x}, x, or null / anything else -> NaN.
double number(const nlohmann::json& j);

}  // namespace silodem::render::detail
