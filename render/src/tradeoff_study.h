#pragma once
// Internal: the `tradeoff` study's folder (accuracy against cost): figures/tradeoff_pareto.png,
// one cost-against-error panel per quantity, and report.html with the recommendations, a table
// of the runs and their errors, and the figure.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

#include "silodem/render/study_renderer.h"

namespace silodem::render::detail {

// `result` is <dir>/result.json, already read. Returns the files written; a figure that cannot be
// drawn is logged and listed in the report, not fatal. Throws RenderError, before writing
// anything, for a result this build cannot read (another schema_version, a piece missing).
std::vector<std::filesystem::path> renderTradeoffStudy(const std::filesystem::path& dir, const nlohmann::json& result,
                                                       const RenderStudyOptions& options);

}  // namespace silodem::render::detail
