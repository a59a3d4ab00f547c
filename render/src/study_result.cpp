#include "study_result.h"

#include <fstream>

#include "silodem/render/render_error.h"

using nlohmann::json;

namespace silodem::render::detail {

const json& member(const json& j, const char* key) {
  static const json kNull;
  if (j.is_object()) {
    auto it = j.find(key);
    if (it != j.end()) return *it;
  }
  return kNull;
}

std::string text(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number()) return j.dump();
  return {};
}

double number(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_object()) {
    const json& v = member(j, "value");
    if (v.is_number()) return v.get<double>();
  }
  return kNaN;
}


json readResultJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RenderError("cannot open " + path.string());
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw RenderError(path.string() + " is not a JSON object");
  return j;
}

studies::StudyResult studyResultFrom(const json& j, const std::filesystem::path& file) {
  try {
    return studies::studyResultFromJson(j);
  } catch (const studies::ResultFormatError& e) {
    throw RenderError(file.string() + ": " + e.what());
  }
}

}  // namespace silodem::render::detail
