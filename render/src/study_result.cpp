#include "study_result.h"

#include <fstream>

#include "silodem/render/render_error.h"

using nlohmann::json;

namespace silodem::render::detail {

namespace {

const json& at(const json& j, const char* key) {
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

Quantity quantity(const json& j) {
  Quantity q;
  q.value = number(j);
  q.unit = text(at(j, "unit"));
  return q;
}

Fit fit(const json& j) {
  Fit f;
  if (!j.is_object()) return f;
  f.present = true;
  f.ok = at(j, "ok").is_boolean() && at(j, "ok").get<bool>();
  f.reason = text(at(j, "reason"));
  f.l = quantity(at(j, "l"));
  f.lErr = quantity(at(j, "l_err"));
  f.kappa = quantity(at(j, "kappa"));
  f.kappaErr = quantity(at(j, "kappa_err"));
  f.rms = quantity(at(j, "rms_residual"));
  f.a = quantity(at(j, "a"));
  f.aErr = quantity(at(j, "a_err"));
  f.z0 = quantity(at(j, "z0"));
  f.rho = quantity(at(j, "rho"));
  const json& range = at(j, "depth_range");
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
  z.edges = numbers(at(j, "bin_edges"));
  z.bulk = numbers(at(j, "bulk"));
  z.wall = numbers(at(j, "wall"));
  z.wallTop = numbers(at(j, "wall_top"));
  const json& cf = at(j, "coulomb_fraction");
  z.coulombBulk = number(at(cf, "bulk"));
  z.coulombWall = number(at(cf, "wall"));
  z.coulombWallTop = number(at(cf, "wall_top"));
  return z;
}

Snapshot snapshot(const json& j) {
  Snapshot s;
  s.label = text(at(j, "label"));
  s.time = quantity(at(j, "time"));
  s.wallDistance = quantity(at(j, "wall_distance"));
  s.height = quantity(at(j, "height"));
  s.saturationStress = quantity(at(j, "saturation_stress"));
  s.apparentMass = quantity(at(j, "apparent_mass"));
  s.packingFraction = quantity(at(j, "packing_fraction"));
  s.density = quantity(at(j, "density"));
  s.particlesFile = text(at(j, "particles_file"));
  const json& sp = at(j, "stress_profile");
  s.stress.z = numbers(at(sp, "z"));
  s.stress.sigmaZZ = numbers(at(sp, "sigma_zz"));
  s.stress.sigmaRR = numbers(at(sp, "sigma_rr"));
  if (!text(at(at(sp, "sigma_zz"), "unit")).empty()) s.stress.sigmaUnit = text(at(at(sp, "sigma_zz"), "unit"));
  s.janssen = fit(at(j, "janssen"));
  s.vanelClement = fit(at(j, "vanel_clement"));
  s.zeta = zeta(at(j, "zeta"));
  return s;
}

std::vector<std::vector<double>> rows(const json& j) {
  const json& a = j.is_object() ? at(j, "values") : j;
  std::vector<std::vector<double>> out;
  if (!a.is_array()) return out;
  for (const json& row : a) out.push_back(numbers(row));
  return out;
}

Displacement displacement(const json& j) {
  Displacement d;
  d.label = text(at(j, "label"));
  d.from = text(at(j, "from"));
  d.to = text(at(j, "to"));
  const json& h = at(j, "histogram");
  d.histEdges = numbers(at(h, "bin_edges"));
  d.histCounts = numbers(at(h, "counts"));
  const json& m = at(j, "map");
  d.rEdges = numbers(at(m, "r_edges"));
  d.zEdges = numbers(at(m, "z_edges"));
  d.meanDz = rows(at(m, "mean_dz"));
  if (!text(at(at(m, "mean_dz"), "unit")).empty()) d.unit = text(at(at(m, "mean_dz"), "unit"));
  d.selection = at(j, "selection");
  return d;
}

Run run(const json& j) {
  Run r;
  r.label = text(at(j, "label"));
  r.wallVelocity = quantity(at(j, "wall_velocity"));
  r.moveTime = quantity(at(j, "move_time"));
  r.moveDistance = quantity(at(j, "move_distance"));
  if (at(j, "snapshots").is_array())
    for (const json& s : at(j, "snapshots")) r.snapshots.push_back(snapshot(s));
  const json& se = at(j, "series");
  r.series.time = numbers(at(se, "time"));
  r.series.wallDistance = numbers(at(se, "wall_distance"));
  r.series.apparentMass = numbers(at(se, "apparent_mass"));
  r.series.saturationStress = numbers(at(se, "saturation_stress"));
  r.series.height = numbers(at(se, "height"));
  r.series.kineticEnergy = numbers(at(se, "kinetic_energy"));
  if (at(se, "phase").is_array())
    for (const json& ph : at(se, "phase")) r.series.phase.push_back(text(ph));
  if (at(j, "displacements").is_array())
    for (const json& d : at(j, "displacements")) r.displacements.push_back(displacement(d));
  return r;
}

}  // namespace

double number(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_object()) {
    const json& v = at(j, "value");
    if (v.is_number()) return v.get<double>();
  }
  return kNaN;
}

std::vector<double> numbers(const json& j) {
  const json& a = j.is_object() ? at(j, "values") : j;
  std::vector<double> out;
  if (!a.is_array()) return out;
  out.reserve(a.size());
  for (const json& v : a) out.push_back(number(v));
  return out;
}

StudyResult readStudyResult(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw RenderError("cannot open " + path.string());
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw RenderError(path.string() + " is not a JSON object");

  StudyResult r;
  r.schemaVersion = at(j, "schema_version").is_number_integer() ? at(j, "schema_version").get<int>() : 0;
  r.study = text(at(j, "study"));
  r.preset = text(at(j, "preset"));
  r.config = at(j, "config");
  r.provenance = at(j, "provenance");
  r.summary = at(j, "summary");
  r.packingJson = at(j, "packing");
  if (at(r.packingJson, "snapshot").is_object()) r.packing = snapshot(at(r.packingJson, "snapshot"));
  if (at(j, "runs").is_array())
    for (const json& run_ : at(j, "runs")) r.runs.push_back(run(run_));
  if (at(r.summary, "runs").is_array())
    for (const json& s : at(r.summary, "runs")) {
      SummaryRun sr;
      sr.label = text(at(s, "label"));
      sr.wallVelocity = quantity(at(s, "wall_velocity"));
      sr.initialSaturationStress = quantity(at(s, "initial_saturation_stress"));
      sr.stopSaturationStress = quantity(at(s, "stop_saturation_stress"));
      sr.finalApparentMass = quantity(at(s, "final_apparent_mass"));
      sr.minSaturationStress = quantity(at(s, "min_saturation_stress"));
      sr.minSaturationWallDistance = quantity(at(s, "min_saturation_wall_distance"));
      sr.finalSaturationStress = quantity(at(s, "final_saturation_stress"));
      sr.finalKappa = quantity(at(s, "final_kappa"));
      sr.finalL = quantity(at(s, "final_l"));
      sr.heightChangePercent = quantity(at(s, "height_change_percent"));
      r.summaryRuns.push_back(sr);
    }
  return r;
}

}  // namespace silodem::render::detail
