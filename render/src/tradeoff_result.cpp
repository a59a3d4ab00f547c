#include "tradeoff_result.h"

#include "silodem/render/render_error.h"
#include "silodem/studies/json_units.h"

namespace silodem::render::detail {

studies::TradeoffResult readTradeoffResult(const nlohmann::json& result, const std::filesystem::path& file) {
  try {
    return studies::tradeoffResultFromJson(result);
  } catch (const studies::ResultFormatError& e) {
    throw RenderError(file.string() + ": " + e.what());
  }
}

}  // namespace silodem::render::detail
