#include "study_result.h"

#include <fstream>

#include "silodem/render/render_error.h"

using nlohmann::json;

namespace silodem::render::detail {

namespace {

Quantity quantity(const json& j) {
  Quantity q;
  q.value = number(j);
  q.unit = text(member(j, "unit"));
  return q;
}

Fit fit(const json& j) {
  Fit f;
  if (!j.is_object()) return f;
  f.present = true;
  f.ok = flag(member(j, "ok"));
  f.reason = text(member(j, "reason"));
  f.l = quantity(member(j, "l"));
  f.lErr = quantity(member(j, "l_err"));
  f.kappa = quantity(member(j, "kappa"));
  f.kappaErr = quantity(member(j, "kappa_err"));
  f.rms = quantity(member(j, "rms_residual"));
  f.a = quantity(member(j, "a"));
  f.aErr = quantity(member(j, "a_err"));
  f.z0 = quantity(member(j, "z0"));
  f.rho = quantity(member(j, "rho"));
  const json& range = member(j, "depth_range");
  std::vector<double> r = numbers(range);
  if (r.size() < 2 && range.is_array() && range.size() >= 2)  // an array of quantities
    r = {number(range[0]), number(range[1])};
  if (r.size() >= 2) {
    f.depthLo = r[0];
    f.depthHi = r[1];
  }
  return f;
}

Zeta zeta(const json& j) {
  Zeta z;
  if (!j.is_object()) return z;
  z.present = true;
  z.edges = numbers(member(j, "bin_edges"));
  z.bulk = numbers(member(j, "bulk"));
  z.wall = numbers(member(j, "wall"));
  z.wallTop = numbers(member(j, "wall_top"));
  const json& cf = member(j, "coulomb_fraction");
  z.coulombBulk = number(member(cf, "bulk"));
  z.coulombWall = number(member(cf, "wall"));
  z.coulombWallTop = number(member(cf, "wall_top"));
  return z;
}

Snapshot snapshot(const json& j) {
  Snapshot s;
  s.label = text(member(j, "label"));
  s.time = quantity(member(j, "time"));
  s.wallDistance = quantity(member(j, "wall_distance"));
  s.height = quantity(member(j, "height"));
  s.saturationStress = quantity(member(j, "saturation_stress"));
  s.apparentMass = quantity(member(j, "apparent_mass"));
  s.packingFraction = quantity(member(j, "packing_fraction"));
  s.density = quantity(member(j, "density"));
  s.particlesFile = text(member(j, "particles_file"));
  const json& sp = member(j, "stress_profile");
  s.stress.z = numbers(member(sp, "z"));
  s.stress.sigmaZZ = numbers(member(sp, "sigma_zz"));
  s.stress.sigmaRR = numbers(member(sp, "sigma_rr"));
  if (!text(member(member(sp, "sigma_zz"), "unit")).empty()) s.stress.sigmaUnit = text(member(member(sp, "sigma_zz"), "unit"));
  s.janssen = fit(member(j, "janssen"));
  s.vanelClement = fit(member(j, "vanel_clement"));
  s.janssenReversed = fit(member(j, "janssen_reversed"));
  s.zeta = zeta(member(j, "zeta"));
  return s;
}

std::vector<std::vector<double>> rows(const json& j) {
  const json& a = j.is_object() ? member(j, "values") : j;
  std::vector<std::vector<double>> out;
  if (!a.is_array()) return out;
  for (const json& row : a) out.push_back(numbers(row));
  return out;
}

Displacement displacement(const json& j) {
  Displacement d;
  d.label = text(member(j, "label"));
  d.from = text(member(j, "from"));
  d.to = text(member(j, "to"));
  const json& h = member(j, "histogram");
  d.histEdges = numbers(member(h, "bin_edges"));
  d.histCounts = numbers(member(h, "counts"));
  const json& m = member(j, "map");
  d.rEdges = numbers(member(m, "r_edges"));
  d.zEdges = numbers(member(m, "z_edges"));
  d.meanDz = rows(member(m, "mean_dz"));
  if (!text(member(member(m, "mean_dz"), "unit")).empty()) d.unit = text(member(member(m, "mean_dz"), "unit"));
  d.selection = member(j, "selection");
  return d;
}

Run run(const json& j) {
  Run r;
  r.label = text(member(j, "label"));
  r.wallVelocity = quantity(member(j, "wall_velocity"));
  r.moveTime = quantity(member(j, "move_time"));
  r.moveDistance = quantity(member(j, "move_distance"));
  if (member(j, "snapshots").is_array())
    for (const json& s : member(j, "snapshots")) r.snapshots.push_back(snapshot(s));
  const json& se = member(j, "series");
  r.series.time = numbers(member(se, "time"));
  r.series.wallDistance = numbers(member(se, "wall_distance"));
  r.series.apparentMass = numbers(member(se, "apparent_mass"));
  r.series.saturationStress = numbers(member(se, "saturation_stress"));
  r.series.height = numbers(member(se, "height"));
  r.series.kineticEnergy = numbers(member(se, "kinetic_energy"));
  if (member(se, "phase").is_array())
    for (const json& ph : member(se, "phase")) r.series.phase.push_back(text(ph));
  if (member(j, "displacements").is_array())
    for (const json& d : member(j, "displacements")) r.displacements.push_back(displacement(d));
  return r;
}

}  // namespace

const json& member(const json& j, const char* key) {
  static const json kNull;
  if (j.is_object()) {
    auto it = j.find(key);
    if (it != j.end()) return *it;
  }
  return kNull;
}

std::string text(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number()) return j.dump();
  return {};
}

bool flag(const json& j) { return j.is_boolean() && j.get<bool>(); }

double number(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_object()) {
    const json& v = member(j, "value");
    if (v.is_number()) return v.get<double>();
  }
  return kNaN;
}

std::vector<double> numbers(const json& j) {
  const json& a = j.is_object() ? member(j, "values") : j;
  std::vector<double> out;
  if (!a.is_array()) return out;
  out.reserve(a.size());
  for (const json& v : a) out.push_back(number(v));
  return out;
}

json readResultJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RenderError("cannot open " + path.string());
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw RenderError(path.string() + " is not a JSON object");
  return j;
}

StudyResult studyResultFrom(const json& j) {
  StudyResult r;
  r.schemaVersion = member(j, "schema_version").is_number_integer() ? member(j, "schema_version").get<int>() : 0;
  r.study = text(member(j, "study"));
  r.preset = text(member(j, "preset"));
  r.config = member(j, "config");
  r.provenance = member(j, "provenance");
  r.summary = member(j, "summary");
  r.packingJson = member(j, "packing");
  if (member(r.packingJson, "snapshot").is_object()) r.packing = snapshot(member(r.packingJson, "snapshot"));
  if (member(j, "runs").is_array())
    for (const json& run_ : member(j, "runs")) r.runs.push_back(run(run_));
  if (member(r.summary, "runs").is_array())
    for (const json& s : member(r.summary, "runs")) {
      SummaryRun sr;
      sr.label = text(member(s, "label"));
      sr.wallVelocity = quantity(member(s, "wall_velocity"));
      sr.initialSaturationStress = quantity(member(s, "initial_saturation_stress"));
      sr.stopSaturationStress = quantity(member(s, "stop_saturation_stress"));
      sr.finalApparentMass = quantity(member(s, "final_apparent_mass"));
      sr.minSaturationStress = quantity(member(s, "min_saturation_stress"));
      sr.minSaturationWallDistance = quantity(member(s, "min_saturation_wall_distance"));
      sr.finalSaturationStress = quantity(member(s, "final_saturation_stress"));
      sr.finalKappa = quantity(member(s, "final_kappa"));
      sr.finalL = quantity(member(s, "final_l"));
      sr.heightChangePercent = quantity(member(s, "height_change_percent"));
      r.summaryRuns.push_back(sr);
    }
  return r;
}

}  // namespace silodem::render::detail
