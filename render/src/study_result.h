#pragma once
// Internal: result.json (studies/SCHEMA.md, version 1) read into plain structs for the
// figures. Lenient on purpose: a missing or malformed piece becomes NaN / empty / absent,
// never an exception, so that old or partial results still render what they can.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace silodem::render::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Quantity {
  double value = kNaN;
  std::string unit;
};

struct Fit {
  bool present = false;  // the key existed
  bool ok = false;
  std::string reason;    // why not ok
  Quantity l, lErr, kappa, kappaErr, rms, a, aErr, z0, rho;
  double depthLo = kNaN, depthHi = kNaN;
};

struct StressProfile {
  std::vector<double> z, sigmaZZ, sigmaRR;
  std::string zUnit = "d", sigmaUnit = "mg/d^2";
};

struct Zeta {
  bool present = false;
  std::vector<double> edges, bulk, wall, wallTop;
  double coulombBulk = kNaN, coulombWall = kNaN, coulombWallTop = kNaN;
};

struct Snapshot {
  std::string label;
  Quantity time, wallDistance, height, saturationStress, apparentMass, packingFraction, density;
  std::string particlesFile;  // relative to the result folder
  StressProfile stress;
  Fit janssen, vanelClement, janssenReversed;
  Zeta zeta;
};

struct Displacement {
  std::string label, from, to;
  std::vector<double> histEdges, histCounts;
  std::vector<double> rEdges, zEdges;
  std::vector<std::vector<double>> meanDz;  // rows over z, columns over r
  std::string unit = "d";
  nlohmann::json selection;
};

struct Series {
  std::vector<double> time, wallDistance, apparentMass, saturationStress, height, kineticEnergy;
  std::vector<std::string> phase;  // "move" or "relax" per point; may be missing
};

struct Run {
  std::string label;
  Quantity wallVelocity, moveTime, moveDistance;
  std::vector<Snapshot> snapshots;
  Series series;
  std::vector<Displacement> displacements;
};

struct SummaryRun {
  std::string label;
  Quantity wallVelocity, initialSaturationStress, minSaturationStress, minSaturationWallDistance,
      stopSaturationStress, finalSaturationStress, finalApparentMass, finalKappa, finalL,
      heightChangePercent;
};

struct StudyResult {
  int schemaVersion = 0;
  std::string study, preset;
  nlohmann::json config, provenance, summary, packingJson;
  std::optional<Snapshot> packing;  // packing.snapshot
  std::vector<Run> runs;
  std::vector<SummaryRun> summaryRuns;
};

// result.json as JSON. Throws RenderError when the file is missing or not a JSON object.
nlohmann::json readResultJson(const std::filesystem::path& resultJson);

// The sweep and pour studies' fields; lenient: anything missing or malformed is left empty.
StudyResult studyResultFrom(const nlohmann::json& result);

// j[key], or null when j is not an object or has no such key.
const nlohmann::json& member(const nlohmann::json& j, const char* key);
// A string, or a number as its JSON text; anything else gives "".
std::string text(const nlohmann::json& j);
// True for JSON true only: a missing or malformed flag counts as not set.
bool flag(const nlohmann::json& j);
// Quantity-or-number: {"value": x}, x, or null / anything else -> NaN.
double number(const nlohmann::json& j);
// {"values": [...]}, or a bare array; null entries -> NaN.
std::vector<double> numbers(const nlohmann::json& j);

}  // namespace silodem::render::detail
