#include "silodem/studies/strict_json.h"

#include <set>
#include <vector>

namespace silodem::studies {

using nlohmann::json;

nlohmann::json parseStrictJson(const std::string& text) {
  // One frame per open object or array: its part of the dotted path ("model", or "[]" for an
  // element of an array), and the keys seen so far.
  struct Frame {
    std::string name;
    bool array = false;
    std::set<std::string> keys;
  };
  std::vector<Frame> open;
  std::string lastKey;
  auto path = [&](const std::string& leaf) {
    std::string p;
    for (size_t i = 1; i < open.size(); ++i)
      p += open[i].name == "[]" || p.empty() ? open[i].name : "." + open[i].name;
    if (leaf.empty()) return p.empty() ? std::string("the top level") : p;
    return p.empty() ? leaf : p + "." + leaf;
  };
  auto onEvent = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        open.push_back({open.empty() ? "" : open.back().array ? "[]" : lastKey,
                        event == json::parse_event_t::array_start, {}});
        // Refused before the parser goes deeper: nothing walks a tree this deep afterwards.
        if (static_cast<int>(open.size()) > kMaxJsonDepth)
          throw JsonStructureError("nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels at " + path(""),
                                   path(""));
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!open.empty()) open.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!open.empty() && !open.back().keys.insert(key).second)
          throw JsonStructureError("duplicate key " + path(key) + " (JSON would silently keep only the last)",
                                   path(key));
        lastKey = key;
        break;
      }
      case json::parse_event_t::value:
        break;
    }
    return true;
  };
  return json::parse(text, onEvent);
}

}  // namespace silodem::studies
