#pragma once
// Continuum fields of one snapshot, coarse-grained from its grains and contacts
// (coarse_grain.h; docs/physics.md, "Coarse-grained fields"), on an axisymmetric (r, z) grid:
// node (k, l) at r[k], z[l]; every field is rows by z, one value a node (NaN: no value, e.g.
// zeta where there are no contacts).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/no_value.h"

namespace silodem::studies {

struct CoarseGrainedResult {
  std::string kernel;            // "gaussian"
  double width = kNoValue;       // w, d
  double cutoff = kNoValue;      // d: sources farther than this from a node in the (r, z) plane add nothing
  std::vector<double> r, z;      // node positions, d
  using Field = std::vector<std::vector<double>>;  // [z][r]
  Field density;                 // m/d^3
  Field sigmaZZ, sigmaRR, sigmaThetaTheta, sigmaRZ;  // mg/d^2, compressive positive
  Field zeta;                    // contact-weighted mean of F_t / (mu F_n), 1
  bool empty() const { return r.empty(); }
};

nlohmann::json toJson(const CoarseGrainedResult& c);
// Throws ResultFormatError naming the piece that is missing or malformed.
CoarseGrainedResult coarseGrainedFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
