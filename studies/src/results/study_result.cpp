#include "silodem/studies/results/study_result.h"

#include "silodem/studies/json_units.h"

namespace silodem::studies {

using nlohmann::json;

namespace {

json toJson(const ProvenanceResult& p) {
  json j = {{"version", p.version}, {"commit", p.commit}, {"build_type", p.buildType},
            {"threads", p.threads}, {"start_time", p.startTime}};
  if (!p.endTime.empty()) {
    j["end_time"] = p.endTime;
    j["wall_seconds"] = quantity(p.wallSeconds, "s");
    j["particle_steps"] = p.particleSteps;
    j["particle_steps_per_second"] = quantity(p.particleStepsPerSecond, "1/s");
    j["resumes"] = p.resumes;
  }
  return j;
}

ProvenanceResult provenanceFromJson(const json& j) {
  ProvenanceResult p;
  p.version = readMember<std::string>(j, "version");
  p.commit = readMember<std::string>(j, "commit");
  p.buildType = readMember<std::string>(j, "build_type");
  p.threads = readMember<int>(j, "threads");
  p.startTime = readMember<std::string>(j, "start_time");
  if (j.contains("end_time")) {
    p.endTime = readMember<std::string>(j, "end_time");
    p.wallSeconds = readQuantity(j, "wall_seconds");
    p.particleSteps = readMember<int64_t>(j, "particle_steps");
    p.particleStepsPerSecond = readQuantity(j, "particle_steps_per_second");
    p.resumes = readMember<int>(j, "resumes");
  }
  return p;
}

}  // namespace

json toJson(const PourInfo& p) {
  return {{"base_grains", p.baseGrains},
          {"pour_time", quantity(p.pourTime, "tau")},
          {"settle_time", quantity(p.settleTime, "tau")},
          {"kinetic_energy_per_particle", quantity(p.kineticEnergy, "mgd")},
          {"particle_steps", p.particleSteps},
          {"wall_seconds", quantity(p.wallSeconds, "s")}};
}

PourInfo pourInfoFromJson(const json& j) {
  PourInfo p;
  p.baseGrains = readMember<int64_t>(j, "base_grains");
  p.pourTime = readQuantity(j, "pour_time");
  p.settleTime = readQuantity(j, "settle_time");
  p.kineticEnergy = readQuantity(j, "kinetic_energy_per_particle");
  p.particleSteps = readMember<int64_t>(j, "particle_steps");
  p.wallSeconds = readQuantity(j, "wall_seconds");
  return p;
}

json toJson(const StudyResult& r) {
  json j;
  j["schema_version"] = r.schemaVersion;
  j["study"] = r.study;
  j["preset"] = r.preset;
  j["config"] = r.config;
  j["complete"] = r.complete;
  j["provenance"] = toJson(r.provenance);
  if (!r.packing) return j;
  const PackingResult& p = *r.packing;
  j["packing"] = {{"file", p.file},
                  {"n_mobile", p.nMobile},
                  {"n_base", p.nBase},
                  {"pour", p.pour ? toJson(*p.pour) : json::object()},
                  {"snapshot", toJson(p.snapshot)}};
  const SnapshotResult& s = p.snapshot;
  json& sum = j["summary"];
  sum["initial"] = {{"saturation_stress", quantity(s.saturationStress, "mg/d^2")},
                    {"height", quantity(s.height, "d")},
                    {"apparent_mass", quantity(s.apparentMass, "1")},
                    {"janssen", toJson(s.janssen)},
                    {"vanel_clement", toJson(s.vanelClement)},
                    {"best_fit", s.bestFit}};
  sum["runs"] = json::array();
  for (const RunSummary& s : r.summaries) sum["runs"].push_back(toJson(s));
  j["runs"] = json::array();
  for (const WallRunResult& run : r.runs) j["runs"].push_back(toJson(run));
  return j;
}

StudyResult studyResultFromJson(const json& j) {
  if (!j.is_object()) throw ResultFormatError("the result is not a JSON object");
  StudyResult r;
  if (!j.contains("schema_version") || !j["schema_version"].is_number_integer())
    throw ResultFormatError("it has no schema_version; this build reads version " +
                            std::to_string(kResultSchemaVersion));
  r.schemaVersion = j["schema_version"].get<int>();
  if (r.schemaVersion != kResultSchemaVersion)
    throw ResultFormatError("schema_version " + std::to_string(r.schemaVersion) + " is not the version " +
                            std::to_string(kResultSchemaVersion) + " this build reads; re-run the study");
  r.study = readMember<std::string>(j, "study");
  r.preset = readMember<std::string>(j, "preset");
  r.config = j.at("config");
  r.complete = readMember<bool>(j, "complete");
  r.provenance = readingPart("provenance", [&] { return provenanceFromJson(j.at("provenance")); });
  if (!j.contains("packing")) return r;
  r.packing = readingPart("packing", [&] {
    const json& p = j.at("packing");
    PackingResult out;
    out.file = readMember<std::string>(p, "file");
    out.nMobile = readMember<int64_t>(p, "n_mobile");
    out.nBase = readMember<int64_t>(p, "n_base");
    const json& pour = p.at("pour");
    if (!pour.empty()) out.pour = readingPart("pour", [&] { return pourInfoFromJson(pour); });
    out.snapshot = readingPart("snapshot", [&] { return snapshotFromJson(p.at("snapshot")); });
    return out;
  });
  const json& runs = j.at("runs");
  for (size_t k = 0; k < runs.size(); ++k)
    r.runs.push_back(readingPart("runs[" + std::to_string(k) + "]", [&] { return wallRunFromJson(runs[k]); }));
  const json& sums = j.at("summary").at("runs");
  for (size_t k = 0; k < sums.size(); ++k)
    r.summaries.push_back(
        readingPart("summary.runs[" + std::to_string(k) + "]", [&] { return runSummaryFromJson(sums[k]); }));
  if (r.summaries.size() != r.runs.size()) throw ResultFormatError("summary.runs and runs differ in length");
  return r;
}

}  // namespace silodem::studies
