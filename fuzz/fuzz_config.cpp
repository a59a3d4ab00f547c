// The config parser on arbitrary text: as the content of a --config file (parsed, layered onto
// a preset, read strictly, range-checked, resource-bounded) and as --set assignments, one per line. Anything but
// a ConfigError (or the JSON parser's own rejection) escaping is a bug, as is any sanitizer
// report.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "silodem/studies/config_io.h"
#include "silodem/studies/strict_json.h"

using namespace silodem::studies;
using nlohmann::json;

namespace {

void check(const json& j) {
  try {
    const StudyConfig c = fromJson(j);
    validate(c);
    // What was accepted must write out and read back to the same thing.
    if (toJson(fromJson(toJson(c))) != toJson(c)) __builtin_trap();
  } catch (const ConfigError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const json preset = toJson(presetConfig("upward-sweep", "tiny"));

  // As loadConfigFile parses a --config file: duplicate keys and deep nesting refused.
  json file = json::value_t::discarded;
  try {
    file = parseStrictJson(text);
  } catch (const json::exception&) {
  } catch (const JsonStructureError&) {
  }
  if (!file.is_discarded()) {
    check(file);
    if (file.is_object()) {
      json layered = preset;
      mergeInto(layered, file);
      check(layered);
    }
  }

  json cfg = preset;
  std::istringstream lines(text);
  std::string line;
  int n = 0;
  while (std::getline(lines, line) && n++ < 64) {
    try {
      applySet(cfg, line);
    } catch (const ConfigError&) {
    }
  }
  check(cfg);
  return 0;
}
