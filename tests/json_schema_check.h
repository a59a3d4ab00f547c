#pragma once
// A validator for the subset of JSON Schema that studies/result.schema.json uses: type,
// required, properties, items, minItems, enum and local $ref. Returns the list of violations,
// each with the JSON pointer where it was found.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace silodem::testing {

inline bool hasType(const nlohmann::json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  if (t == "integer") return v.is_number_integer();
  if (t == "number") return v.is_number();
  return false;
}

inline void checkSchema(const nlohmann::json& value, const nlohmann::json& schema, const nlohmann::json& root,
                        const std::string& where, std::vector<std::string>& errors) {
  if (schema.contains("$ref")) {
    const std::string ref = schema["$ref"];
    const nlohmann::json& target = root.at(nlohmann::json::json_pointer(ref.substr(1)));
    checkSchema(value, target, root, where, errors);
    return;
  }
  if (schema.contains("type")) {
    bool ok = false;
    if (schema["type"].is_array()) {
      for (const auto& t : schema["type"]) ok = ok || hasType(value, t);
    } else {
      ok = hasType(value, schema["type"]);
    }
    if (!ok) { errors.push_back(where + ": expected type " + schema["type"].dump()); return; }
  }
  if (schema.contains("enum")) {
    bool ok = false;
    for (const auto& e : schema["enum"]) ok = ok || e == value;
    if (!ok) errors.push_back(where + ": " + value.dump() + " not in " + schema["enum"].dump());
  }
  if (value.is_object()) {
    for (const auto& k : schema.value("required", nlohmann::json::array()))
      if (!value.contains(k.get<std::string>())) errors.push_back(where + ": missing key " + k.dump());
    const nlohmann::json properties = schema.value("properties", nlohmann::json::object());
    for (const auto& [k, sub] : properties.items())
      if (value.contains(k)) checkSchema(value[k], sub, root, where + "/" + k, errors);
  }
  if (value.is_array()) {
    if (schema.contains("minItems") && value.size() < schema["minItems"].get<size_t>())
      errors.push_back(where + ": fewer than " + schema["minItems"].dump() + " items");
    if (schema.contains("items"))
      for (size_t i = 0; i < value.size(); ++i)
        checkSchema(value[i], schema["items"], root, where + "/" + std::to_string(i), errors);
  }
}

inline std::vector<std::string> validateAgainst(const nlohmann::json& value, const nlohmann::json& schema) {
  std::vector<std::string> errors;
  checkSchema(value, schema, schema, "", errors);
  return errors;
}

}  // namespace silodem::testing
