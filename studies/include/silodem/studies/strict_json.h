#pragma once
// JSON text from outside (config files, --set values, result.json, checkpoint headers) parsed
// strictly: nlohmann::json silently keeps the last of two equal keys, so {"dt": -1, "dt": 1e-4}
// would pass with a value the user may not have meant, and a nesting 100,000 deep overflows
// the stack of whatever walks the tree afterwards. Both are refused while parsing.
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace silodem::studies {

// Deep enough for every file silodem writes (result.json nests about 8 levels).
inline constexpr int kMaxJsonDepth = 64;

// A duplicate key or a nesting deeper than kMaxJsonDepth. what(): "duplicate key model.dt"
// or "nesting deeper than 64 levels at ...".
struct JsonStructureError : std::runtime_error {
  JsonStructureError(const std::string& message, std::string key_)
      : std::runtime_error(message), key(std::move(key_)) {}
  std::string key;  // dotted path of the duplicate key or of the too-deep value
};

// Throws JsonStructureError as above, nlohmann::json::parse_error for text that is not JSON.
nlohmann::json parseStrictJson(const std::string& text);

// A value as one line of JSON text for a message: strings quoted, bytes that are not UTF-8
// replaced (dump() would throw on them). The one way messages quote what came from outside.
inline std::string jsonText(const nlohmann::json& v) {
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace silodem::studies
