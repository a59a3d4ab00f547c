#include "silodem/studies/results/study_result.h"

#include "silodem/studies/json_units.h"
#include "silodem/studies/results/paper_comparison.h"

namespace silodem::studies {

using nlohmann::json;

json toJson(const ProvenanceResult& p) {
  json j = {{"version", p.version}, {"commit", p.commit}, {"build_type", p.buildType},
            {"threads", p.threads}, {"start_time", p.startTime}};
  // Written only where replicas ran side by side: one after the other is what a reader assumes.
  if (p.replicasSideBySide > 1) j["replicas_side_by_side"] = p.replicasSideBySide;
  if (!p.endTime.empty()) {
    j["end_time"] = p.endTime;
    j["wall_seconds"] = quantity(p.wallSeconds, "s");
    j["particle_steps"] = p.particleSteps;
    j["particle_steps_per_second"] = quantity(p.particleStepsPerSecond, "1/s");
    j["resumes"] = p.resumes;
  }
  // Only an imported run names its engine; a silodem run is silodem's.
  if (p.engine != "silodem")
    j["engine"] = {{"name", p.engine},
                   {"version", p.engineVersion},
                   {"ranks", p.ranks},
                   {"source", p.source},
                   {"poured_by", p.pouredBy}};
  return j;
}

ProvenanceResult provenanceFromJson(const json& j) {
  ProvenanceResult p;
  p.version = readMember<std::string>(j, "version");
  p.commit = readMember<std::string>(j, "commit");
  p.buildType = readMember<std::string>(j, "build_type");
  p.threads = readMember<int>(j, "threads");
  p.startTime = readMember<std::string>(j, "start_time");
  if (j.contains("replicas_side_by_side")) p.replicasSideBySide = readMember<int>(j, "replicas_side_by_side");
  if (j.contains("end_time")) {
    p.endTime = readMember<std::string>(j, "end_time");
    p.wallSeconds = readQuantity(j, "wall_seconds");
    p.particleSteps = readMember<int64_t>(j, "particle_steps");
    p.particleStepsPerSecond = readQuantity(j, "particle_steps_per_second");
    p.resumes = readMember<int>(j, "resumes");
  }
  if (j.contains("engine")) {
    const json& e = j.at("engine");
    p.engine = readMember<std::string>(e, "name");
    p.engineVersion = readMember<std::string>(e, "version");
    p.ranks = readMember<int>(e, "ranks");
    p.source = readMember<std::string>(e, "source");
    // Absent in imports written before LAMMPS could pour: silodem poured those.
    p.pouredBy = e.contains("poured_by") ? readMember<std::string>(e, "poured_by") : "silodem";
  }
  return p;
}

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

namespace {

json toJson(const PackingResult& p) {
  return {{"replica", p.replica},
          {"seed", p.seed},
          {"file", p.file},
          {"n_mobile", p.nMobile},
          {"n_base", p.nBase},
          {"pour", p.pour ? toJson(*p.pour) : json::object()},
          {"snapshot", toJson(p.snapshot)}};
}

PackingResult packingFromJson(const json& p) {
  PackingResult out;
  out.replica = readMember<int>(p, "replica");
  out.seed = readMember<uint64_t>(p, "seed");
  out.file = readMember<std::string>(p, "file");
  out.nMobile = readMember<int64_t>(p, "n_mobile");
  out.nBase = readMember<int64_t>(p, "n_base");
  const json& pour = p.at("pour");
  if (!pour.empty()) out.pour = readingPart("pour", [&] { return pourInfoFromJson(pour); });
  out.snapshot = readingPart("snapshot", [&] { return snapshotFromJson(p.at("snapshot")); });
  return out;
}

json toJson(const InitialSummary& s) {
  json j = {{"best_fit", s.bestFit}};
  for (const InitialField& f : initialFields()) j[f.key] = toJson(s.*f.member, f.unit);
  return j;
}

InitialSummary initialFromJson(const json& j) {
  InitialSummary s;
  s.bestFit = readMember<std::vector<std::string>>(j, "best_fit");
  for (const InitialField& f : initialFields())
    s.*f.member = readingPart(f.key, [&] { return replicaStatFromJson(j.at(f.key)); });
  return s;
}

double fitValue(const FitResult& f, double FitResult::*member) { return f.ok ? f.*member : kNoValue; }

}  // namespace

const std::vector<InitialField>& initialFields() {
  using S = const SnapshotResult&;
  static const std::vector<InitialField> fields{
      {"saturation_stress", "mg/d^2", &InitialSummary::saturationStress, [](S n) { return n.saturationStress; }},
      {"height", "d", &InitialSummary::height, [](S n) { return n.height; }},
      {"apparent_mass", "1", &InitialSummary::apparentMass, [](S n) { return n.apparentMass; }},
      {"packing_fraction", "1", &InitialSummary::packingFraction, [](S n) { return n.packingFraction; }},
      {"janssen_kappa", "1", &InitialSummary::janssenKappa, [](S n) { return fitValue(n.janssen, &FitResult::kappa); }},
      {"janssen_l", "d", &InitialSummary::janssenL, [](S n) { return fitValue(n.janssen, &FitResult::l); }},
      {"vanel_clement_kappa", "1", &InitialSummary::vanelClementKappa,
       [](S n) { return fitValue(n.vanelClement, &FitResult::kappa); }},
      {"vanel_clement_l", "d", &InitialSummary::vanelClementL, [](S n) { return fitValue(n.vanelClement, &FitResult::l); }},
      {"vanel_clement_a", "d", &InitialSummary::vanelClementA, [](S n) { return fitValue(n.vanelClement, &FitResult::a); }}};
  return fields;
}

InitialSummary summarizeInitial(const std::vector<PackingResult>& packings) {
  InitialSummary s;
  for (const InitialField& f : initialFields()) {
    std::vector<double> v;
    for (const PackingResult& p : packings) v.push_back(f.of(p.snapshot));
    s.*f.member = replicaStat(v);
  }
  for (const PackingResult& p : packings) s.bestFit.push_back(p.snapshot.bestFit);
  return s;
}

std::vector<const WallRunResult*> StudyResult::runsOf(int replica) const {
  std::vector<const WallRunResult*> out;
  for (size_t i = 0; i < runs.size() && i < runReplica.size(); ++i)
    if (runReplica[i] == replica) out.push_back(&runs[i]);
  return out;
}

void summarize(StudyResult& r) {
  r.initial = summarizeInitial(r.packings);
  r.speeds.clear();
  r.bands.clear();
  // The replicas with every speed done; the speeds are those of replica 0.
  const size_t speeds = r.runsOf(0).size();
  std::vector<int> done;
  for (int k = 0; k < r.replicas; ++k)
    if (!r.runsOf(k).empty() && r.runsOf(k).size() == speeds) done.push_back(k);
  for (size_t j = 0; j < speeds; ++j) {
    std::vector<RunSummary> perReplica;
    std::vector<const SeriesResult*> series;
    for (int k : done) {
      const WallRunResult* run = r.runsOf(k)[j];
      for (size_t i = 0; i < r.runs.size(); ++i)
        if (&r.runs[i] == run) perReplica.push_back(r.summaries[i]);
      series.push_back(&run->series);
    }
    r.speeds.push_back(summarizeSpeed(perReplica));
    r.bands.push_back(seriesBand(series));
  }
  const nlohmann::json packing = r.config.value("packing", nlohmann::json::object());
  r.paper = compareWithPaper(r, packing.value("n", 0), packing.value("radius", 0.0));
}

namespace {

json toJson(const PaperComparison& c) {
  json rows = json::array();
  for (const PaperRow& r : c.rows)
    rows.push_back({{"claim", r.claim}, {"paper", r.paper}, {"ours", r.ours}, {"verdict", r.verdict}, {"reason", r.reason}});
  return {{"scale", c.scale}, {"rows", rows}};
}

PaperComparison paperFromJson(const json& j) {
  PaperComparison c;
  c.scale = readMember<std::string>(j, "scale");
  for (const json& r : j.at("rows"))
    c.rows.push_back({readMember<std::string>(r, "claim"), readMember<std::string>(r, "paper"),
                      readMember<std::string>(r, "ours"), readMember<std::string>(r, "verdict"),
                      readMember<std::string>(r, "reason")});
  return c;
}

}  // namespace

json toJson(const StudyResult& r) {
  json j;
  j["schema_version"] = r.schemaVersion;
  j["study"] = r.study;
  j["preset"] = r.preset;
  j["config"] = r.config;
  j["complete"] = r.complete;
  j["provenance"] = toJson(r.provenance);
  j["replicas"] = r.replicas;
  j["packings"] = json::array();
  for (const PackingResult& p : r.packings) j["packings"].push_back(toJson(p));
  j["runs"] = json::array();
  for (size_t i = 0; i < r.runs.size(); ++i) {
    json run = toJson(r.runs[i]);
    run["replica"] = r.runReplica.at(i);
    j["runs"].push_back(std::move(run));
  }
  json& sum = j["summary"];
  sum["replicas"] = r.replicas;
  sum["initial"] = toJson(r.initial);
  sum["runs"] = json::array();
  for (size_t i = 0; i < r.summaries.size(); ++i) {
    json s = toJson(r.summaries[i]);
    s["replica"] = r.runReplica.at(i);
    sum["runs"].push_back(std::move(s));
  }
  sum["speeds"] = json::array();
  for (const SpeedSummary& s : r.speeds) sum["speeds"].push_back(toJson(s));
  sum["series"] = json::array();
  for (const SeriesBand& b : r.bands) sum["series"].push_back(toJson(b));
  sum["paper"] = toJson(r.paper);
  return j;
}

namespace {

// An array member, or ResultFormatError naming it.
const json& arrayMember(const json& j, const char* key) {
  const json& a = j.at(key);
  if (!a.is_array()) throw ResultFormatError(std::string("\"") + key + "\" is not an array");
  return a;
}

StudyResult readStudyResult(const json& j);

}  // namespace

StudyResult studyResultFromJson(const json& j) {
  try {
    return readStudyResult(j);
  } catch (const json::exception& e) {
    throw ResultFormatError(e.what());
  }
}

namespace {

StudyResult readStudyResult(const json& j) {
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
  r.replicas = readMember<int>(j, "replicas");
  const json& packings = arrayMember(j, "packings");
  for (size_t k = 0; k < packings.size(); ++k)
    r.packings.push_back(readingPart("packings[" + std::to_string(k) + "]", [&] { return packingFromJson(packings[k]); }));
  const json& runs = arrayMember(j, "runs");
  for (size_t k = 0; k < runs.size(); ++k) {
    const std::string where = "runs[" + std::to_string(k) + "]";
    r.runs.push_back(readingPart(where, [&] { return wallRunFromJson(runs[k]); }));
    r.runReplica.push_back(readingPart(where, [&] { return readMember<int>(runs[k], "replica"); }));
  }
  const json& sum = j.at("summary");
  readingPart("summary", [&] {
    r.initial = readingPart("initial", [&] { return initialFromJson(sum.at("initial")); });
    const json& sums = arrayMember(sum, "runs");
    for (size_t k = 0; k < sums.size(); ++k)
      r.summaries.push_back(readingPart("runs[" + std::to_string(k) + "]", [&] { return runSummaryFromJson(sums[k]); }));
    const json& speeds = arrayMember(sum, "speeds");
    for (size_t k = 0; k < speeds.size(); ++k)
      r.speeds.push_back(readingPart("speeds[" + std::to_string(k) + "]", [&] { return speedSummaryFromJson(speeds[k]); }));
    const json& bands = arrayMember(sum, "series");
    for (size_t k = 0; k < bands.size(); ++k)
      r.bands.push_back(readingPart("series[" + std::to_string(k) + "]", [&] { return seriesBandFromJson(bands[k]); }));
    r.paper = readingPart("paper", [&] { return paperFromJson(sum.at("paper")); });
  });
  if (r.summaries.size() != r.runs.size()) throw ResultFormatError("summary.runs and runs differ in length");
  if (r.bands.size() != r.speeds.size()) throw ResultFormatError("summary.series and summary.speeds differ in length");
  if (r.runReplica.size() != r.runs.size()) throw ResultFormatError("a run has no replica");
  return r;
}

}  // namespace

}  // namespace silodem::studies
