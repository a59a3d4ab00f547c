// The strict JSON parser (strict_json.h): duplicate keys and deep nesting refused with the
// dotted path, while equal keys in different objects (the runs of a result.json) are fine.
#include <gtest/gtest.h>

#include <string>

#include "silodem/studies/strict_json.h"

using namespace silodem::studies;

namespace {

std::string refusedKey(const std::string& text) {
  try {
    parseStrictJson(text);
  } catch (const JsonStructureError& e) {
    return e.key;
  }
  return "(accepted)";
}

TEST(StrictJson, DuplicateKeysAreNamedByTheirPath) {
  EXPECT_EQ(refusedKey(R"({"a": 1, "a": 2})"), "a");
  EXPECT_EQ(refusedKey(R"({"model": {"dt": -1, "dt": 1e-4}})"), "model.dt");
  EXPECT_EQ(refusedKey(R"({"runs": [{"x": 1}, {"y": 1, "y": 2}]})"), "runs[].y");
}

TEST(StrictJson, EqualKeysInDifferentObjectsAreAccepted) {
  const auto j = parseStrictJson(R"({"runs": [{"label": "a", "n": 1}, {"label": "b", "n": 2}], "n": 3,
                                      "m": {"n": 4, "k": {"n": 5}}})");
  EXPECT_EQ(j["runs"][1]["label"], "b");
  EXPECT_EQ(j["m"]["k"]["n"], 5);
}

TEST(StrictJson, NestingIsBoundedAtItsStatedDepth) {
  const auto nested = [](int depth) { return std::string(depth, '[') + std::string(depth, ']'); };
  EXPECT_NO_THROW(parseStrictJson(nested(kMaxJsonDepth)));
  EXPECT_THROW(parseStrictJson(nested(kMaxJsonDepth + 1)), JsonStructureError);
  // Far deeper than any stack could take if the tree were built and walked.
  EXPECT_THROW(parseStrictJson(nested(100000)), JsonStructureError);
}

TEST(StrictJson, TextThatIsNotJsonIsTheParsersError) {
  EXPECT_THROW(parseStrictJson("{\"a\": "), nlohmann::json::parse_error);
}

}  // namespace
