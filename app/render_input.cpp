#include "render_input.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/results/study_result.h"
#include "silodem/studies/results/tradeoff_result.h"
#include "silodem/studies/strict_json.h"

namespace silodem::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void refuse(const fs::path& file, const std::string& why) {
  throw RenderInputError(file.string() + ": " + why);
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back().push_back(c);
  }
  return out;
}

bool finiteNumber(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

// A snapshot CSV as snapshot.cpp writes it: a header, then one row of finite numbers a grain.
void checkCsv(const fs::path& csv, long long expectedRows) {
  std::string bytes;
  try {
    bytes = studies::readFile(csv.string());
  } catch (const std::exception& e) {
    refuse(csv, std::string("cannot read the snapshot: ") + e.what());
  }
  std::istringstream in(bytes);
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') {
      header = cells(line);
      break;
    }
  for (const char* need : {"x", "y", "z", "radius"})
    if (std::find(header.begin(), header.end(), need) == header.end())
      refuse(csv, std::string("no column '") + need + "' in the header");
  long long rows = 0;
  for (long long lineNo = 2; std::getline(in, line); ++lineNo) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> c = cells(line);
    if (c.size() != header.size())
      refuse(csv, "line " + std::to_string(lineNo) + " has " + std::to_string(c.size()) + " cells, the header " +
                      std::to_string(header.size()) + " (a truncated or damaged file)");
    for (size_t k = 0; k < c.size(); ++k)
      if (!finiteNumber(c[k]))
        refuse(csv, "line " + std::to_string(lineNo) + ", column " + header[k] + ": \"" + c[k].substr(0, 40) +
                        "\" is not a finite number");
    ++rows;
  }
  if (expectedRows >= 0 && rows != expectedRows)
    refuse(csv, std::to_string(rows) + " rows, but result.json's packing has " + std::to_string(expectedRows) +
                    " grains (a truncated file?)");
}

const json& field(const json& j, const char* key, json::value_t type, const fs::path& file) {
  auto it = j.find(key);
  if (it == j.end() || it->type() != type)
    refuse(file, std::string(key) + " must be " + (type == json::value_t::object ? "an object" : "a string"));
  return *it;
}

}  // namespace

void checkRenderInput(const std::string& dirName) {
  const fs::path dir = dirName;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) refuse(dir, ec ? ec.message() : "no such run folder");
  const fs::path file = dir / "result.json";
  json r;
  try {
    r = studies::parseStrictJson(studies::readFile(file.string()));
  } catch (const std::exception& e) {
    refuse(file, std::string("not a readable silodem result: ") + e.what());
  }
  if (!r.is_object()) refuse(file, std::string("holds a JSON ") + r.type_name() + ", not a silodem result object");
  const std::string study = field(r, "study", json::value_t::string, file).get<std::string>();
  field(r, "config", json::value_t::object, file);
  if (study == "tradeoff") {
    // A grid of runs with no snapshots (tradeoff.h): its shape is all there is to check.
    try {
      studies::tradeoffResultFromJson(r);
    } catch (const studies::ResultFormatError& e) {
      refuse(file, std::string("not a silodem result this build reads: ") + e.what());
    }
    return;
  }
  studies::StudyResult result;
  try {
    result = studies::studyResultFromJson(r);
  } catch (const studies::ResultFormatError& e) {
    refuse(file, std::string("not a silodem result this build reads: ") + e.what());
  }
  // Every snapshot's CSV, with one row a grain of its replica's packing.
  std::vector<long long> grains;
  for (const studies::PackingResult& p : result.packings) {
    grains.push_back(p.nMobile + p.nBase);
    checkCsv(dir / p.snapshot.particlesFile, grains.back());
  }
  for (size_t i = 0; i < result.runs.size(); ++i) {
    const int k = result.runReplica[i];
    if (k < 0 || static_cast<size_t>(k) >= grains.size())
      refuse(file, "runs[" + std::to_string(i) + "] is of replica " + std::to_string(k) + ", which has no packing");
    for (const studies::SnapshotResult& s : result.runs[i].snapshots) checkCsv(dir / s.particlesFile, grains[k]);
  }
}

}  // namespace silodem::app
