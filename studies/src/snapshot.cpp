#include "silodem/studies/snapshot.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/fits.h"
#include "silodem/studies/measurements.h"
#include "silodem/studies/scene_setup.h"

namespace silodem::studies {

namespace {

RegionResult regionResult(const Region& r) { return {r.rMax, r.zMin, r.zMax}; }

FitResult fitResult(const ProfileFit& f) {
  FitResult r;
  r.ok = f.ok;
  r.model = f.model;
  if (!f.ok) {
    // A failed fit's numbers are a rejected estimate: only say why.
    r.reason = f.reason;
    return r;
  }
  r.l = f.l;
  r.lErr = f.lErr;
  r.kappa = f.kappa;
  r.kappaErr = f.kappaErr;
  if (f.model == "vanel-clement") {
    r.a = f.a;
    r.aErr = f.aErr;
  }
  r.rmsResidual = f.rmsResidual;
  r.points = f.n;
  r.depthMin = f.depthMin;
  r.depthMax = f.depthMax;
  r.z0 = f.z0;
  r.rho = f.rho;
  return r;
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
  writeCsv(snap.particles, zInitial, csvPath);
  SnapshotResult& m = snap.measured;
  m.label = label;
  m.time = time;
  m.wallDistance = wallDistance;
  m.particlesFile = csvRel;
  m.baseTop = top;
  m.height = h.z0;
  m.heightDefinition = h.definition;
  m.packingFraction = pf.phi;
  m.density = pf.density;
  m.packingFractionMethod = pf.method;
  m.bulkRegion = regionResult(pf.region);
  m.stress = {sp.z, sp.sigmaZZ, sp.sigmaRR, sp.count, sp.slabThickness, sp.method};
  m.saturationStress = sat.value;
  m.saturationSpread = sat.stddev;
  m.saturationDepthMin = sat.depthMin;
  m.saturationDepthMax = sat.depthMax;
  m.apparentMass = am.value;
  m.baseLoad = am.baseLoad;
  m.janssen = fitResult(jf);
  m.vanelClement = fitResult(vc);
  m.janssenReversed = fitResult(rj);
  m.bestFit = bestFitModel(m.janssen, m.vanelClement, m.janssenReversed);
  const ZetaRegions& zr = zh.regions;
  m.zeta = {zh.binEdges,        zh.bulk,       zh.wall,       zh.wallTop, zh.coulombBulk, zh.coulombWall,
            zh.coulombWallTop, regionResult(zr.bulk), zr.wallZMin, zr.wallZMax, zr.wallTopZMin};
  const Observables o = sim.observe();
  m.kineticEnergyPerParticle = o.mobileCount ? (o.kineticTranslational + o.kineticRotational) / o.mobileCount : 0.0;
  m.maxOverlap = o.maxOverlap;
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

DisplacementResult measureDisplacement(const Snapshot& from, const Snapshot& to, const std::string& label,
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
  const Displacements d = displacements(a, b, from.measured.height, o);
  DisplacementResult r;
  r.label = label;
  r.from = from.measured.label;
  r.to = to.measured.label;
  r.zInitialMin = d.zMin;
  r.zInitialMax = d.zMax;
  r.particles = d.selected;
  r.histogramEdges = d.histogramEdges;
  r.histogramCounts = d.histogramCounts;
  r.rEdges = d.rEdges;
  r.zEdges = d.zEdges;
  r.meanDz = d.meanDz;
  r.mapCounts = d.mapCounts;
  return r;
}

}  // namespace silodem::studies
