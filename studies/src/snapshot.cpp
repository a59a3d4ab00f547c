#include "silodem/studies/snapshot.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/coarse_grain.h"
#include "silodem/studies/fits.h"
#include "silodem/studies/grain_stress.h"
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

// One row a grain: where it is (9 digits, as displacements of 1e-3 d are measured from these),
// what it is, how it moves and its stress tensor (6 digits). The header names every column;
// readers find columns by name.
void writeParticleCsv(const ParticleArrays& p, const std::vector<double>& zInitial,
                      const std::vector<GrainStress>& stress, const std::string& path) {
  std::string s = "id,x,y,z,radius,immobile,z_initial,vx,vy,vz,wx,wy,wz,s_xx,s_yy,s_zz,s_xy,s_xz,s_yz\n";
  s.reserve(s.size() + p.size() * 220);
  char row[512];
  for (size_t i = 0; i < p.size(); ++i) {
    const GrainStress& g = stress[i];
    std::snprintf(row, sizeof row,
                  "%lld,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                  static_cast<long long>(p.id[i]), p.pos[i].x, p.pos[i].y, p.pos[i].z, p.radius[i],
                  int(p.immobile[i]), i < zInitial.size() ? zInitial[i] : p.pos[i].z, p.vel[i].x, p.vel[i].y,
                  p.vel[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z, g.xx, g.yy, g.zz, g.xy, g.xz, g.yz);
    s += row;
  }
  writeFileAtomic(path, s);
}

// "base" is a pair with a grain of the fixed base: the contacts through which the base carries
// the pile, told apart from the pairs of two mobile grains.
const char* kindName(ContactKind k, bool withBase) {
  switch (k) {
    case ContactKind::Pair: return withBase ? "base" : "pair";
    case ContactKind::SideWall: return "side-wall";
    case ContactKind::Floor: return "floor";
  }
  return "unknown";
}

// One row a contact: the grains by id (-1 for a wall), the line it is drawn as (centre of i to
// the partner's centre, or to the contact point on a wall), the force on i, its normal and
// tangential sizes, the mobilisation zeta = F_t / (mu F_n) and the overlap.
void writeContactCsv(const SnapshotView& v, const std::string& path) {
  std::string s = "id_i,id_j,kind,x_i,y_i,z_i,x_j,y_j,z_j,fx,fy,fz,fn,ft,zeta,overlap\n";
  s.reserve(s.size() + v.contacts.size() * 200);
  char row[512];
  for (const ContactRecord& c : v.contacts) {
    const Vec3 a = v.pos[c.i], b = a - c.branch;
    std::snprintf(row, sizeof row, "%lld,%lld,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                  static_cast<long long>(v.id[c.i]), c.j >= 0 ? static_cast<long long>(v.id[c.j]) : -1LL,
                  kindName(c.kind, c.j >= 0 && (v.immobile[c.i] || v.immobile[c.j])), a.x, a.y, a.z, b.x, b.y, b.z, c.force.x, c.force.y, c.force.z, c.fn, c.ft,
                  contactZeta(c, v.mu, v.muWall), c.overlap);
    s += row;
  }
  writeFileAtomic(path, s);
}

}  // namespace

Snapshot takeSnapshot(const Simulation& sim, const std::string& label, double time, double wallDistance,
                      const StudyConfig& cfg, const std::vector<double>& zInitial, const std::string& csvPath,
                      const std::string& csvRel) {
  const Observables o = sim.observe();
  SnapshotState state{sim.particles(), sim.contacts(),
                      o.mobileCount ? (o.kineticTranslational + o.kineticRotational) / o.mobileCount : 0.0,
                      o.maxOverlap};
  return measureSnapshot(std::move(state), sim.config(), label, time, wallDistance, cfg, zInitial, csvPath, csvRel);
}

Snapshot measureSnapshot(SnapshotState state, const SceneConfig& scene, const std::string& label, double time,
                         double wallDistance, const StudyConfig& cfg, const std::vector<double>& zInitial,
                         const std::string& csvPath, const std::string& csvRel) {
  Snapshot snap;
  snap.particles = std::move(state.particles);
  snap.contacts = std::move(state.contacts);
  const SnapshotView v = makeSnapshotView(snap.particles, snap.contacts, scene);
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
  writeParticleCsv(snap.particles, zInitial, grainStresses(v), csvPath);
  writeContactCsv(v, contactCsvPath(csvPath));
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
  // The continuum fields of the snapshots the figures and the questions about them need; the
  // moving ones are many and change little from one to the next.
  const bool coarseGrained = label == "packing" || label == "start" || label == "stop" || label == "relaxed" ||
                             (cfg.measure.cg_moving && label.rfind("moving-", 0) == 0);
  // The tradeoff times its runs and keeps no fields: it does not pay for them.
  if (cfg.measure.cg_width > 0 && coarseGrained && cfg.study != "tradeoff") {
    CoarseGrainOptions cg;
    cg.width = cfg.measure.cg_width;
    cg.spacing = cfg.measure.cg_spacing;
    m.coarseGrained = coarseGrain(v, cg);
  }
  m.kineticEnergyPerParticle = state.kineticEnergyPerParticle;
  m.maxOverlap = state.maxOverlap;
  return snap;
}

SeriesPoint measureSeriesPoint(const Simulation& sim, const StudyConfig& cfg) {
  const std::vector<ContactRecord> contacts = sim.contacts();
  const Observables o = sim.observe();
  return measureSeriesPoint(makeSnapshotView(sim.particles(), contacts, sim.config()), cfg,
                            o.mobileMass > 0 ? o.baseLoad / o.mobileMass : NAN);
}

SeriesPoint measureSeriesPoint(const SnapshotView& v, const StudyConfig& cfg, double apparentMassValue) {
  const double top = baseTop(v);
  const Height h = pileHeight(v);
  StressProfileOptions so;
  so.slabThickness = cfg.measure.slab_thickness;
  const StressProfile sp = stressProfile(v, top, h.z0, so);
  const SaturationStress sat = saturationStress(sp, top, h.z0);
  return {h.z0, apparentMassValue, sat.value};
}

void appendSeriesSample(SeriesResult& s, double time, double wallDistance, const SeriesPoint& p, double kineticEnergy,
                        const char* phase) {
  s.time.push_back(time);
  s.wallDistance.push_back(wallDistance);
  s.apparentMass.push_back(p.apparentMass);
  s.saturationStress.push_back(p.saturation);
  s.height.push_back(p.z0);
  s.kineticEnergy.push_back(kineticEnergy);
  s.phase.push_back(phase);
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
