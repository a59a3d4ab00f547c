#include "silodem/studies/snapshot.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/fits.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/measurements.h"
#include "silodem/studies/scene_setup.h"

namespace silodem::studies {

namespace {

nlohmann::json regionJson(const Region& r) {
  return {{"r_max", quantity(r.rMax, "d")}, {"z_min", quantity(r.zMin, "d")}, {"z_max", quantity(r.zMax, "d")}};
}

nlohmann::json fitJson(const ProfileFit& f) {
  nlohmann::json j;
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
  j["points"] = f.n;
  j["depth_range"] = quantities(std::vector<double>{f.depthMin, f.depthMax}, "d");
  j["z0"] = quantity(f.z0, "d");
  j["rho"] = quantity(f.rho, "m/d^3");
  return j;
}

void writeCsv(const ParticleArrays& p, const std::vector<double>& zInitial, const std::string& path) {
  std::ostringstream s;
  s.precision(9);
  s << "id,x,y,z,radius,immobile,z_initial\n";
  for (size_t i = 0; i < p.size(); ++i)
    s << p.id[i] << ',' << p.pos[i].x << ',' << p.pos[i].y << ',' << p.pos[i].z << ',' << p.radius[i] << ','
      << int(p.immobile[i]) << ',' << (i < zInitial.size() ? zInitial[i] : p.pos[i].z) << '\n';
  writeFileAtomic(path, s.str());
}

}  // namespace

Snapshot takeSnapshot(const Simulation& sim, const std::string& label, double time, double wallDistance,
                      const StudyConfig& cfg, const std::vector<double>& zInitial, const std::string& csvPath,
                      const std::string& csvRel) {
  Snapshot snap;
  snap.label = label;
  snap.time = time;
  snap.wallDistance = wallDistance;
  snap.particles = sim.particles();
  snap.contacts = sim.contacts();
  const SnapshotView v = makeSnapshotView(snap.particles, snap.contacts, sim.config());
  const double top = baseTop(v);
  const Height h = pileHeight(v);
  const PackingFraction pf = packingFraction(v, top, h.z0);
  StressProfileOptions so;
  so.slabThickness = cfg.measure.slab_thickness;
  const StressProfile sp = stressProfile(v, top, h.z0, so);
  const SaturationStress sat = saturationStress(sp, top, h.z0);
  const ApparentMass am = apparentMass(v);
  ProfileFitSetup fs;
  fs.z0 = h.z0;
  fs.rho = pf.density;
  fs.muWall = cfg.model.contact.mu_wall;
  fs.cylinderRadius = cfg.packing.radius;
  fs.depthMin = cfg.measure.fit_top_exclude;
  fs.depthMax = h.z0 - top - cfg.measure.fit_base_exclude;
  const ProfileFit jf = fitJanssen(sp.z, sp.sigmaZZ, fs);
  const ProfileFit vc = fitVanelClement(sp.z, sp.sigmaZZ, fs);
  const ProfileFit rj = fitReversedJanssen(sp.z, sp.sigmaZZ, fs);
  ZetaOptions zo;
  zo.bins = cfg.measure.zeta_bins;
  const ZetaHistograms zh = zetaHistograms(v, top, h.z0, zo);
  snap.z0 = h.z0;
  snap.baseTop = top;
  snap.saturation = sat.value;
  snap.apparentMass = am.value;

  writeCsv(snap.particles, zInitial, csvPath);
  nlohmann::json& j = snap.json;
  j["label"] = label;
  j["time"] = quantity(time, "tau");
  j["wall_distance"] = quantity(wallDistance, "d");
  j["particles_file"] = csvRel;
  j["base_top"] = quantity(top, "d");
  j["height"] = quantity(h.z0, "d");
  j["height_definition"] = h.definition;
  j["packing_fraction"] = quantity(pf.phi, "1");
  j["density"] = quantity(pf.density, "m/d^3");
  j["packing_fraction_method"] = pf.method;
  j["bulk_region"] = regionJson(pf.region);
  j["stress_profile"] = {{"z", quantities(sp.z, "d")},
                         {"sigma_zz", quantities(sp.sigmaZZ, "mg/d^2")},
                         {"sigma_rr", quantities(sp.sigmaRR, "mg/d^2")},
                         {"count", sp.count},
                         {"slab_thickness", quantity(sp.slabThickness, "d")},
                         {"method", sp.method}};
  j["saturation_stress"] = quantity(sat.value, "mg/d^2");
  j["saturation_stress_spread"] = quantity(sat.stddev, "mg/d^2");
  j["saturation_depth_range"] = quantities(std::vector<double>{sat.depthMin, sat.depthMax}, "d");
  j["apparent_mass"] = quantity(am.value, "1");
  j["base_load"] = quantity(am.baseLoad, "mg");
  j["janssen"] = fitJson(jf);
  j["vanel_clement"] = fitJson(vc);
  j["janssen_reversed"] = fitJson(rj);
  const ZetaRegions& zr = zh.regions;
  j["zeta"] = {{"bin_edges", quantities(zh.binEdges, "1")},
               {"bulk", zh.bulk},
               {"wall", zh.wall},
               {"wall_top", zh.wallTop},
               {"coulomb_fraction",
                {{"bulk", quantity(zh.coulombBulk, "1")},
                 {"wall", quantity(zh.coulombWall, "1")},
                 {"wall_top", quantity(zh.coulombWallTop, "1")}}},
               {"regions",
                {{"bulk", regionJson(zr.bulk)},
                 {"wall", {{"z_min", quantity(zr.wallZMin, "d")}, {"z_max", quantity(zr.wallZMax, "d")}}},
                 {"wall_top", {{"z_min", quantity(zr.wallTopZMin, "d")}}}}}};
  const Observables o = sim.observe();
  j["kinetic_energy_per_particle"] =
      quantity(o.mobileCount ? (o.kineticTranslational + o.kineticRotational) / o.mobileCount : 0.0, "mgd");
  j["max_overlap"] = quantity(o.maxOverlap, "d");
  return snap;
}

SeriesPoint measureSeriesPoint(const Simulation& sim, const StudyConfig& cfg) {
  const std::vector<ContactRecord> contacts = sim.contacts();
  const SnapshotView v = makeSnapshotView(sim.particles(), contacts, sim.config());
  const double top = baseTop(v);
  const Height h = pileHeight(v);
  StressProfileOptions so;
  so.slabThickness = cfg.measure.slab_thickness;
  const StressProfile sp = stressProfile(v, top, h.z0, so);
  const SaturationStress sat = saturationStress(sp, top, h.z0);
  const Observables o = sim.observe();
  return {h.z0, o.mobileMass > 0 ? o.baseLoad / o.mobileMass : NAN, sat.value};
}

nlohmann::json displacementJson(const Snapshot& from, const Snapshot& to, const std::string& label,
                                const StudyConfig& cfg) {
  const SceneConfig scene = sceneFor(cfg);
  const SnapshotView a = makeSnapshotView(from.particles, from.contacts, scene);
  const SnapshotView b = makeSnapshotView(to.particles, to.contacts, scene);
  DisplacementOptions o;
  o.minHeightAboveFloor = cfg.measure.dz_min_z;
  o.topExclusion = cfg.measure.dz_top_exclude;
  o.histogramBinWidth = cfg.measure.dz_bin;
  o.mapRBin = cfg.measure.map_dr;
  o.mapZBin = cfg.measure.map_dz;
  const Displacements d = displacements(a, b, from.z0, o);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : d.meanDz) {
    nlohmann::json r = nlohmann::json::array();
    for (double x : row) r.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    rows.push_back(r);
  }
  return {{"label", label},
          {"from", from.label},
          {"to", to.label},
          {"selection",
           {{"z_initial_min", quantity(d.zMin, "d")}, {"z_initial_max", quantity(d.zMax, "d")},
            {"particles", d.selected}}},
          {"histogram", {{"bin_edges", quantities(d.histogramEdges, "d")}, {"counts", d.histogramCounts}}},
          {"map",
           {{"r_edges", quantities(d.rEdges, "d")},
            {"z_edges", quantities(d.zEdges, "d")},
            {"mean_dz", {{"values", rows}, {"unit", "d"}}},
            {"counts", d.mapCounts}}}};
}

}  // namespace silodem::studies
