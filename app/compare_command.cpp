#include "compare_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "index_keeper.h"
#include "output_checks.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/results/comparison.h"
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/strict_json.h"
#ifdef SILODEM_HAVE_RENDER
#include "silodem/render/compare_renderer.h"
#endif

namespace silodem::app {

namespace fs = std::filesystem;

namespace {

struct Refused {
  std::string what;
};

studies::StudyResult readFinished(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Refused{dir + ": no such result folder"};
  const std::string file = dir + "/result.json";
  nlohmann::json j;
  try {
    j = studies::parseStrictJson(studies::readFile(file));
  } catch (const std::exception& e) {
    throw Refused{file + ": not a readable silodem result: " + e.what()};
  }
  if (j.is_object() && j.value("study", "") == "tradeoff")
    throw Refused{file + ": a tradeoff result; compare reads pour and sweep results"};
  studies::StudyResult r;
  try {
    r = studies::studyResultFromJson(j);
  } catch (const studies::ResultFormatError& e) {
    throw Refused{file + ": not a silodem result this build reads: " + e.what()};
  }
  if (!r.complete) throw Refused{file + ": the study has not finished (silodem resume " + dir + ")"};
  return r;
}

std::string cell(const studies::ReplicaStat& s) {
  if (s.count == 0) return "n/a";
  return studies::formatWithError(s.mean, s.sem);
}

void printTable(const studies::Comparison& c) {
  std::printf("compare %s: %zu results; differences from %s, in standard errors (z); * beyond 2\n", c.study.c_str(),
              c.names.size(), c.names[0].c_str());
  for (size_t k = 0; k < c.names.size(); ++k) std::printf("  [%zu] %s\n", k + 1, c.names[k].c_str());
  if (!c.config.empty()) {
    std::printf("config differences:\n");
    for (const studies::ConfigDifference& d : c.config) {
      std::printf("  %-36s", d.key.c_str());
      for (const nlohmann::json& v : d.values) std::printf(" %s", v.is_null() ? "(absent)" : v.dump().c_str());
      std::printf("\n");
    }
  }
  std::string group;
  for (const studies::ComparedNumber& n : c.numbers) {
    if (n.group != group) std::printf("%s:\n", (group = n.group).c_str());
    std::printf("  %-30s %-7s", n.key.c_str(), n.unit.c_str());
    for (size_t k = 0; k < n.stats.size(); ++k) {
      std::printf(" [%zu] %-20s", k + 1, cell(n.stats[k]).c_str());
      if (k == 0) continue;
      if (std::isfinite(n.z[k]))
        std::printf(" z = %+.2f%s", n.z[k], std::fabs(n.z[k]) > 2 ? "*" : " ");
      else
        std::printf(" z = n/a  ");
    }
    std::printf("\n");
  }
  for (const std::string& u : c.unmatched) std::printf("not compared: %s is missing in a result\n", u.c_str());
}

}  // namespace

int compareCommand(const CompareOptions& o) {
  std::vector<studies::StudyResult> results;
  try {
    if (o.dirs.size() < 2) throw Refused{"compare needs two or more result folders"};
    for (const std::string& d : o.dirs) results.push_back(readFinished(d));
  } catch (const Refused& r) {
    std::fprintf(stderr, "silodem: compare: %s\n", r.what.c_str());
    return kExitBadInput;
  }
  studies::Comparison c;
  try {
    c = studies::compareResults(o.dirs, results);
  } catch (const studies::ResultFormatError& e) {
    std::fprintf(stderr, "silodem: compare: %s\n", e.what());
    return kExitBadInput;
  }
  const std::string out = o.outGiven ? o.outDir : freshOutDir("compare");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (const std::string why = ec ? ec.message() : probeWritable(out); !why.empty()) {
    std::fprintf(stderr, "silodem: compare: --out %s: %s\n", out.c_str(), why.c_str());
    return kExitBadInput;
  }
  printTable(c);
  studies::writeFileAtomic(out + "/compare.json", toJson(c).dump(1) + "\n");
  std::printf("comparison: %s/compare.json\n", out.c_str());
#ifdef SILODEM_HAVE_RENDER
  if (o.render) {
    try {
      auto log = [&](const std::string& m) {
        if (!o.quiet) std::fprintf(stderr, "render: %s\n", m.c_str());
      };
      render::renderComparison(out, c, results, log);
      std::printf("page:       %s/compare.html\n", out.c_str());
      if (const auto index = updateIndexOf(out, o.quiet)) std::printf("index:      %s\n", index->c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "silodem: compare: figures not drawn: %s\n", e.what());
      return kExitFailed;
    }
  }
#endif
  return kExitOk;
}

}  // namespace silodem::app
