// Golden regression: the tiny studies' headline numbers (result.json "summary": the packings'
// numbers per replica and every run's) against the values stored in tests/golden/tiny.json.
// A change that moves any of them fails here; if the change is meant, regenerate the file on
// purpose (tests/golden/regenerate.sh) and say why in the commit.
//
// Tolerances. A trajectory's bits hold for one instruction set (engineIsa(): -march=native),
// and a tiny study is chaotic, so the stored numbers come with the ISA that made them. On that
// ISA the run is the same bit for bit: relative 1e-9, absolute 1e-12 (room for a libm that
// rounds differently). On another ISA the study is another realisation of the same chaotic
// runs: there each number must be within a factor of 2 of the stored one (or within 0.05 of
// it, for numbers near zero), which catches only gross regressions, and the test says so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <unistd.h>

#include "silodem/engine/simulation.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/study.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace silodem;
using namespace silodem::studies;

namespace {

const char* kStudies[] = {"upward-sweep", "downward-sweep"};

// Every number of the summary's packing and run entries, by a path such as
// "initial.saturation_stress[1]" or "runs[0].final_kappa" (null where the result has none).
void flatten(const json& j, const std::string& path, json& out) {
  if (j.is_object()) {
    if (j.contains("value") && j.contains("unit")) {
      out[path] = j["value"];
      return;
    }
    if (j.contains("values") && j.contains("unit")) {
      for (size_t k = 0; k < j["values"].size(); ++k) out[path + "[" + std::to_string(k) + "]"] = j["values"][k];
      return;
    }
    for (const auto& [key, v] : j.items()) flatten(v, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array()) {
    for (size_t k = 0; k < j.size(); ++k) flatten(j[k], path + "[" + std::to_string(k) + "]", out);
  } else if (j.is_number()) {
    out[path] = j;
  }
}

json headlineNumbers(const json& result) {
  json out = json::object();
  const json& s = result.at("summary");
  flatten(s.at("initial"), "initial", out);
  flatten(s.at("runs"), "runs", out);
  return out;
}

json runTiny(const std::string& study, const fs::path& dir) {
  const ResolvedConfig rc = resolveConfig(study, "tiny", "", {});
  StudyOptions o;
  o.outDir = (dir / study).string();
  o.packingCache = (dir / "packings").string();
  o.provenance = {"test", "test", "test"};
  return runStudy(rc.config, o);
}

}  // namespace

TEST(Golden, TinyStudiesKeepTheirHeadlineNumbers) {
  const fs::path dir = fs::temp_directory_path() / ("silodem-golden-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  json numbers = json::object();
  for (const char* study : kStudies) numbers[study] = headlineNumbers(runTiny(study, dir));
  fs::remove_all(dir);

  const std::string path = std::string(SILODEM_SOURCE_DIR) + "/tests/golden/tiny.json";
  if (const char* regenerate = std::getenv("SILODEM_REGENERATE_GOLDEN"); regenerate && std::string(regenerate) == "1") {
    const json golden = {
        {"about", "headline numbers of the tiny upward and downward sweeps (tests/test_golden.cpp); regenerate with "
                  "tests/golden/regenerate.sh and say why in the commit"},
        {"isa", engineIsa()},
        {"same_isa", {{"relative", 1e-9}, {"absolute", 1e-12}}},
        {"other_isa", {{"factor", 2.0}, {"absolute", 0.05}}},
        {"numbers", numbers}};
    writeFileAtomic(path, golden.dump(1) + "\n");
    GTEST_SKIP() << "wrote " << path;
  }
  const json golden = json::parse(readFile(path));
  const bool sameIsa = golden.at("isa") == engineIsa();
  const json& tol = golden.at(sameIsa ? "same_isa" : "other_isa");
  const double abs = tol.at("absolute").get<double>();
  const double rel = sameIsa ? tol.at("relative").get<double>() : 0.0;
  const double factor = sameIsa ? 1.0 : tol.at("factor").get<double>();
  if (!sameIsa)
    std::printf("golden numbers are of an engine built with '%s', this one is '%s': compared within a factor of %g "
                "(or %g absolute): another realisation of chaotic runs\n",
                golden.at("isa").get<std::string>().c_str(), engineIsa(), factor, abs);
  auto close = [&](double a, double b) {
    if (std::fabs(a - b) <= abs + rel * std::fabs(a)) return true;
    return !sameIsa && a * b > 0 && std::max(std::fabs(a), std::fabs(b)) <= factor * std::min(std::fabs(a), std::fabs(b));
  };
  int compared = 0;
  for (const char* study : kStudies) {
    const json& want = golden.at("numbers").at(study);
    const json& got = numbers.at(study);
    for (const auto& [key, v] : want.items()) {
      ASSERT_TRUE(got.contains(key)) << study << ": " << key << " is no longer in the summary";
      if (v.is_null() || got[key].is_null()) {
        EXPECT_EQ(v.is_null(), got[key].is_null()) << study << ": " << key << " stored " << v << ", now " << got[key];
        continue;
      }
      const double a = v.get<double>(), b = got[key].get<double>();
      EXPECT_TRUE(close(a, b)) << study << ": " << key << " stored " << a << ", now " << b;
      ++compared;
    }
    for (const auto& [key, v] : got.items())
      EXPECT_TRUE(want.contains(key)) << study << ": " << key << " is new; regenerate tests/golden/tiny.json";
  }
  EXPECT_GT(compared, 30);
}
