#pragma once
// Internal: the `tradeoff` study's result.json read for drawing, through the one JSON form of
// its structs (studies/include/silodem/studies/results/tradeoff_result.h).

#include <nlohmann/json.hpp>

#include <filesystem>

#include "silodem/studies/results/tradeoff_result.h"

namespace silodem::render::detail {

// `result` is the content of `file`. Throws RenderError naming the file: for a tradeoff result
// of another schema_version (with the version found and the one this build reads), and for one
// that lacks a piece or holds one of the wrong type (naming it).
studies::TradeoffResult readTradeoffResult(const nlohmann::json& result, const std::filesystem::path& file);

}  // namespace silodem::render::detail
