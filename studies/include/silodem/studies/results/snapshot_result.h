#pragma once
// What one snapshot measured (snapshot.cpp takes it; studies/SCHEMA.md, "snapshot"): the typed
// form that result.json, checkpoints and the figures all read and write through
// toJson / snapshotFromJson. Plain numbers in the units of SCHEMA.md; NaN where a measurement
// could not be made (null in JSON).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/coarse_grained_result.h"
#include "silodem/studies/results/no_value.h"

namespace silodem::studies {

// A stress-profile fit (fits.h): when !ok only the model and the reason are kept.
struct FitResult {
  bool ok = false;
  std::string model;   // "janssen", "vanel-clement" or "janssen-reversed"
  std::string reason;  // why not ok
  double l = kNoValue, lErr = kNoValue, kappa = kNoValue, kappaErr = kNoValue;
  double a = kNoValue, aErr = kNoValue;  // Vanel-Clement only
  double rmsResidual = kNoValue;         // mg/d^2
  int points = 0;
  double depthMin = kNoValue, depthMax = kNoValue, z0 = kNoValue, rho = kNoValue;
  // The residual per degree of freedom, sqrt(SSR / (points - parameters)): how fits with
  // different numbers of parameters are compared. NaN when !ok.
  double residualPerDegreeOfFreedom() const;
};

// Which fit describes the profile best: the ok fit with the smallest residual per degree of
// freedom; "none" when no fit is ok.
std::string bestFitModel(const FitResult& janssen, const FitResult& vanelClement, const FitResult& reversed);

struct RegionResult {
  double rMax = kNoValue, zMin = kNoValue, zMax = kNoValue;  // d
};

struct StressProfileResult {
  std::vector<double> z, sigmaZZ, sigmaRR;  // slab centres (d), stresses (mg/d^2)
  std::vector<int64_t> count;               // particles per slab
  double slabThickness = kNoValue;
  std::string method;
};

struct ZetaResult {
  std::vector<double> binEdges;
  std::vector<int64_t> bulk, wall, wallTop;  // contacts per bin
  double coulombBulk = kNoValue, coulombWall = kNoValue, coulombWallTop = kNoValue;
  RegionResult bulkRegion;
  double wallZMin = kNoValue, wallZMax = kNoValue, wallTopZMin = kNoValue;
};

struct SnapshotResult {
  std::string label;
  double time = kNoValue;          // tau since the run began
  double wallDistance = kNoValue;  // d
  std::string particlesFile;       // CSV, relative to the result folder
  double baseTop = kNoValue, height = kNoValue;
  std::string heightDefinition;
  double packingFraction = kNoValue, density = kNoValue;
  std::string packingFractionMethod;
  RegionResult bulkRegion;
  StressProfileResult stress;
  double saturationStress = kNoValue, saturationSpread = kNoValue;
  double saturationDepthMin = kNoValue, saturationDepthMax = kNoValue;
  double apparentMass = kNoValue, baseLoad = kNoValue;
  FitResult janssen, vanelClement, janssenReversed;
  std::string bestFit;  // bestFitModel() of the three
  ZetaResult zeta;
  double kineticEnergyPerParticle = kNoValue, maxOverlap = kNoValue;
  // Absent (empty) where the study does not coarse-grain this snapshot, and in results written
  // before the fields existed.
  CoarseGrainedResult coarseGrained;
};

// The contact network beside a snapshot's particle file (SCHEMA.md):
// "snapshots/run0_stop.csv" -> "snapshots/run0_stop_contacts.csv".
std::string contactCsvPath(const std::string& particleCsv);

nlohmann::json toJson(const FitResult& f);
FitResult fitFromJson(const nlohmann::json& j);
nlohmann::json toJson(const SnapshotResult& s);
// Throws ResultFormatError (json_units.h) naming the missing or malformed member.
SnapshotResult snapshotFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
