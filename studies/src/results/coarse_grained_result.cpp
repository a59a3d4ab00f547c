#include "silodem/studies/results/coarse_grained_result.h"

#include "silodem/studies/json_units.h"

namespace silodem::studies {

using nlohmann::json;

namespace {

// The fields in SCHEMA.md's order: key, unit, member.
struct FieldKey {
  const char* key;
  const char* unit;
  CoarseGrainedResult::Field CoarseGrainedResult::*member;
};
const FieldKey kFields[] = {{"density", "m/d^3", &CoarseGrainedResult::density},
                            {"sigma_zz", "mg/d^2", &CoarseGrainedResult::sigmaZZ},
                            {"sigma_rr", "mg/d^2", &CoarseGrainedResult::sigmaRR},
                            {"sigma_thetatheta", "mg/d^2", &CoarseGrainedResult::sigmaThetaTheta},
                            {"sigma_rz", "mg/d^2", &CoarseGrainedResult::sigmaRZ},
                            {"zeta", "1", &CoarseGrainedResult::zeta}};

}  // namespace

json toJson(const CoarseGrainedResult& c) {
  json j = {{"kernel", c.kernel},
            {"width", quantity(c.width, "d")},
            {"cutoff", quantity(c.cutoff, "d")},
            {"r", quantities(c.r, "d")},
            {"z", quantities(c.z, "d")}};
  for (const FieldKey& f : kFields) j[f.key] = {{"unit", f.unit}, {"rows", numberRows(c.*f.member)}};
  return j;
}

CoarseGrainedResult coarseGrainedFromJson(const json& j) {
  CoarseGrainedResult c;
  c.kernel = readMember<std::string>(j, "kernel");
  c.width = readQuantity(j, "width");
  c.cutoff = readQuantity(j, "cutoff");
  c.r = readQuantities(j, "r");
  c.z = readQuantities(j, "z");
  for (const FieldKey& f : kFields) {
    c.*f.member = readingPart(f.key, [&] { return readNumberRows(j.at(f.key).at("rows")); });
    const auto& rows = c.*f.member;
    if (rows.size() != c.z.size()) throw ResultFormatError(std::string(f.key) + ": not one row a z");
    for (const auto& row : rows)
      if (row.size() != c.r.size()) throw ResultFormatError(std::string(f.key) + ": a row not one value a r");
  }
  return c;
}

}  // namespace silodem::studies
