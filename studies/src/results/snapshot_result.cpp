#include "silodem/studies/results/snapshot_result.h"

#include <cmath>

#include "silodem/studies/json_units.h"

namespace silodem::studies {

using nlohmann::json;

namespace {

json regionJson(const RegionResult& r) {
  return {{"r_max", quantity(r.rMax, "d")}, {"z_min", quantity(r.zMin, "d")}, {"z_max", quantity(r.zMax, "d")}};
}

RegionResult regionFromJson(const json& j) {
  return {readQuantity(j, "r_max"), readQuantity(j, "z_min"), readQuantity(j, "z_max")};
}

int parameters(const std::string& model) { return model == "vanel-clement" ? 2 : 1; }

}  // namespace

double FitResult::residualPerDegreeOfFreedom() const {
  const int dof = points - parameters(model);
  if (!ok || dof <= 0) return kNoValue;
  return rmsResidual * std::sqrt(static_cast<double>(points) / dof);
}

std::string bestFitModel(const FitResult& janssen, const FitResult& vanelClement, const FitResult& reversed) {
  std::string best = "none";
  double bestResidual = INFINITY;
  for (const FitResult* f : {&janssen, &vanelClement, &reversed}) {
    const double r = f->residualPerDegreeOfFreedom();
    if (f->ok && r < bestResidual) {
      bestResidual = r;
      best = f->model;
    }
  }
  return best;
}

json toJson(const FitResult& f) {
  json j;
  j["ok"] = f.ok;
  j["model"] = f.model;
  // A failed fit's numbers are a rejected estimate: only say why.
  if (!f.ok) {
    j["reason"] = f.reason;
    return j;
  }
  j["l"] = quantity(f.l, "d");
  j["l_err"] = quantity(f.lErr, "d");
  j["kappa"] = quantity(f.kappa, "1");
  j["kappa_err"] = quantity(f.kappaErr, "1");
  if (f.model == "vanel-clement") {
    j["a"] = quantity(f.a, "d");
    j["a_err"] = quantity(f.aErr, "d");
  }
  j["rms_residual"] = quantity(f.rmsResidual, "mg/d^2");
  j["points"] = f.points;
  j["depth_range"] = quantities(std::vector<double>{f.depthMin, f.depthMax}, "d");
  j["z0"] = quantity(f.z0, "d");
  j["rho"] = quantity(f.rho, "m/d^3");
  return j;
}

FitResult fitFromJson(const json& j) {
  FitResult f;
  f.ok = readMember<bool>(j, "ok");
  f.model = readMember<std::string>(j, "model");
  if (!f.ok) {
    f.reason = readMember<std::string>(j, "reason");
    return f;
  }
  f.l = readQuantity(j, "l");
  f.lErr = readQuantity(j, "l_err");
  f.kappa = readQuantity(j, "kappa");
  f.kappaErr = readQuantity(j, "kappa_err");
  if (f.model == "vanel-clement") {
    f.a = readQuantity(j, "a");
    f.aErr = readQuantity(j, "a_err");
  }
  f.rmsResidual = readQuantity(j, "rms_residual");
  f.points = readMember<int>(j, "points");
  const std::vector<double> range = readQuantities(j, "depth_range");
  if (range.size() != 2) throw ResultFormatError("\"depth_range\": not two numbers");
  f.depthMin = range[0];
  f.depthMax = range[1];
  f.z0 = readQuantity(j, "z0");
  f.rho = readQuantity(j, "rho");
  return f;
}

json toJson(const SnapshotResult& s) {
  json j;
  j["label"] = s.label;
  j["time"] = quantity(s.time, "tau");
  j["wall_distance"] = quantity(s.wallDistance, "d");
  j["particles_file"] = s.particlesFile;
  j["base_top"] = quantity(s.baseTop, "d");
  j["height"] = quantity(s.height, "d");
  j["height_definition"] = s.heightDefinition;
  j["packing_fraction"] = quantity(s.packingFraction, "1");
  j["density"] = quantity(s.density, "m/d^3");
  j["packing_fraction_method"] = s.packingFractionMethod;
  j["bulk_region"] = regionJson(s.bulkRegion);
  const StressProfileResult& sp = s.stress;
  j["stress_profile"] = {{"z", quantities(sp.z, "d")},
                         {"sigma_zz", quantities(sp.sigmaZZ, "mg/d^2")},
                         {"sigma_rr", quantities(sp.sigmaRR, "mg/d^2")},
                         {"count", sp.count},
                         {"slab_thickness", quantity(sp.slabThickness, "d")},
                         {"method", sp.method}};
  j["saturation_stress"] = quantity(s.saturationStress, "mg/d^2");
  j["saturation_stress_spread"] = quantity(s.saturationSpread, "mg/d^2");
  j["saturation_depth_range"] = quantities(std::vector<double>{s.saturationDepthMin, s.saturationDepthMax}, "d");
  j["apparent_mass"] = quantity(s.apparentMass, "1");
  j["base_load"] = quantity(s.baseLoad, "mg");
  j["janssen"] = toJson(s.janssen);
  j["vanel_clement"] = toJson(s.vanelClement);
  j["janssen_reversed"] = toJson(s.janssenReversed);
  j["best_fit"] = s.bestFit;
  const ZetaResult& z = s.zeta;
  j["zeta"] = {{"bin_edges", quantities(z.binEdges, "1")},
               {"bulk", z.bulk},
               {"wall", z.wall},
               {"wall_top", z.wallTop},
               {"coulomb_fraction",
                {{"bulk", quantity(z.coulombBulk, "1")},
                 {"wall", quantity(z.coulombWall, "1")},
                 {"wall_top", quantity(z.coulombWallTop, "1")}}},
               {"regions",
                {{"bulk", regionJson(z.bulkRegion)},
                 {"wall", {{"z_min", quantity(z.wallZMin, "d")}, {"z_max", quantity(z.wallZMax, "d")}}},
                 {"wall_top", {{"z_min", quantity(z.wallTopZMin, "d")}}}}}};
  j["kinetic_energy_per_particle"] = quantity(s.kineticEnergyPerParticle, "mgd");
  j["max_overlap"] = quantity(s.maxOverlap, "d");
  if (!s.coarseGrained.empty()) j["coarse_grained"] = toJson(s.coarseGrained);
  return j;
}

std::string contactCsvPath(const std::string& particleCsv) {
  const bool csv = particleCsv.size() > 4 && particleCsv.compare(particleCsv.size() - 4, 4, ".csv") == 0;
  return (csv ? particleCsv.substr(0, particleCsv.size() - 4) : particleCsv) + "_contacts.csv";
}

SnapshotResult snapshotFromJson(const json& j) {
  SnapshotResult s;
  s.label = readMember<std::string>(j, "label");
  s.time = readQuantity(j, "time");
  s.wallDistance = readQuantity(j, "wall_distance");
  s.particlesFile = readMember<std::string>(j, "particles_file");
  s.baseTop = readQuantity(j, "base_top");
  s.height = readQuantity(j, "height");
  s.heightDefinition = readMember<std::string>(j, "height_definition");
  s.packingFraction = readQuantity(j, "packing_fraction");
  s.density = readQuantity(j, "density");
  s.packingFractionMethod = readMember<std::string>(j, "packing_fraction_method");
  s.bulkRegion = readingPart("bulk_region", [&] { return regionFromJson(j.at("bulk_region")); });
  s.stress = readingPart("stress_profile", [&] {
    const json& p = j.at("stress_profile");
    StressProfileResult sp;
    sp.z = readQuantities(p, "z");
    sp.sigmaZZ = readQuantities(p, "sigma_zz");
    sp.sigmaRR = readQuantities(p, "sigma_rr");
    sp.count = readMember<std::vector<int64_t>>(p, "count");
    sp.slabThickness = readQuantity(p, "slab_thickness");
    sp.method = readMember<std::string>(p, "method");
    if (sp.sigmaZZ.size() != sp.z.size() || sp.sigmaRR.size() != sp.z.size() || sp.count.size() != sp.z.size())
      throw ResultFormatError("arrays differ in length");
    return sp;
  });
  s.saturationStress = readQuantity(j, "saturation_stress");
  s.saturationSpread = readQuantity(j, "saturation_stress_spread");
  const std::vector<double> range = readQuantities(j, "saturation_depth_range");
  if (range.size() != 2) throw ResultFormatError("\"saturation_depth_range\": not two numbers");
  s.saturationDepthMin = range[0];
  s.saturationDepthMax = range[1];
  s.apparentMass = readQuantity(j, "apparent_mass");
  s.baseLoad = readQuantity(j, "base_load");
  s.janssen = readingPart("janssen", [&] { return fitFromJson(j.at("janssen")); });
  s.vanelClement = readingPart("vanel_clement", [&] { return fitFromJson(j.at("vanel_clement")); });
  s.janssenReversed = readingPart("janssen_reversed", [&] { return fitFromJson(j.at("janssen_reversed")); });
  s.bestFit = readMember<std::string>(j, "best_fit");
  s.zeta = readingPart("zeta", [&] {
    const json& z = j.at("zeta");
    ZetaResult r;
    r.binEdges = readQuantities(z, "bin_edges");
    r.bulk = readMember<std::vector<int64_t>>(z, "bulk");
    r.wall = readMember<std::vector<int64_t>>(z, "wall");
    r.wallTop = readMember<std::vector<int64_t>>(z, "wall_top");
    const json& c = z.at("coulomb_fraction");
    r.coulombBulk = readQuantity(c, "bulk");
    r.coulombWall = readQuantity(c, "wall");
    r.coulombWallTop = readQuantity(c, "wall_top");
    const json& g = z.at("regions");
    r.bulkRegion = regionFromJson(g.at("bulk"));
    r.wallZMin = readQuantity(g.at("wall"), "z_min");
    r.wallZMax = readQuantity(g.at("wall"), "z_max");
    r.wallTopZMin = readQuantity(g.at("wall_top"), "z_min");
    return r;
  });
  s.kineticEnergyPerParticle = readQuantity(j, "kinetic_energy_per_particle");
  s.maxOverlap = readQuantity(j, "max_overlap");
  // Optional: only some snapshots are coarse-grained, and older results have none.
  if (j.contains("coarse_grained"))
    s.coarseGrained = readingPart("coarse_grained", [&] { return coarseGrainedFromJson(j.at("coarse_grained")); });
  return s;
}

}  // namespace silodem::studies
