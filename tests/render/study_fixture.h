#pragma once
// A tiny but complete study result folder, written by the tests through the typed results'
// one writer (silodem/studies/results/study_result.h): result.json with a packing snapshot,
// runs with snapshots, series, displacements and a summary, and the particle CSVs. Numbers
// are synthetic but shaped like the paper's.

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "silodem/studies/results/study_result.h"
#include "test_fixture.h"

namespace fixture {

using namespace silodem::studies;

// Writes a CSV with the schema's header; `lift` moves particles near the wall up.
inline void writeCsv(const std::filesystem::path& file, const SyntheticPacking& p, double lift, double cylinder) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  out << "id,x,y,z,radius,immobile,z_initial\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool near = !p.immobile[i] && std::hypot(p.x[i], p.y[i]) > cylinder - 1.5;
    out << i << ',' << p.x[i] << ',' << p.y[i] << ',' << p.z[i] + (near ? lift : 0.0) << ',' << p.radius[i] << ','
        << p.immobile[i] << ',' << p.zInitial[i] << '\n';
  }
}

inline FitResult fit(bool ok, double l, double a, double z0, bool vc) {
  FitResult f;
  f.ok = ok;
  f.model = vc ? "vanel-clement" : "janssen";
  if (!ok) {
    f.reason = "did not converge";
    return f;
  }
  f.l = l;
  f.lErr = 0.3;
  f.kappa = 5.0 / (2 * 0.5 * l);
  f.kappaErr = 0.01;
  f.rmsResidual = 0.2;
  f.points = 18;
  f.depthMin = 0.0;
  f.depthMax = z0 - 2;
  f.z0 = z0;
  f.rho = 0.6;
  if (vc) {
    f.a = a;
    f.aErr = 0.2;
  }
  return f;
}

inline SnapshotResult snapshot(const std::string& label, double t, double wall, const std::string& file, double z0,
                               double l, double a, bool janssenOk, double wallZeta) {
  SnapshotResult s;
  s.label = label;
  s.time = t;
  s.wallDistance = wall;
  s.particlesFile = file;
  s.baseTop = 2;
  s.height = z0;
  s.heightDefinition = "mean top layer";
  s.packingFraction = 0.6;
  s.density = 0.6 * 6 / M_PI;
  s.packingFractionMethod = "exact-overlap";
  s.bulkRegion = {3, 4, z0 - 3};
  for (double zz = 2.5; zz < z0; zz += 1.0) {
    const double depth = z0 - zz;
    const double st = depth < a ? 0.6 * depth : 0.6 * (a + l * (1 - std::exp(-(depth - a) / l)));
    s.stress.z.push_back(zz);
    s.stress.sigmaZZ.push_back(st + 0.15 * std::sin(zz));
    s.stress.sigmaRR.push_back(0.5 * st);
    s.stress.count.push_back(40);
  }
  s.stress.slabThickness = 1.0;
  s.stress.method = "virial-slab";
  s.saturationStress = 0.6 * (a + l);
  s.apparentMass = 0.4;
  s.janssen = fit(janssenOk, l, a, z0, false);
  s.vanelClement = fit(true, l, a, z0, true);
  s.janssenReversed.model = "janssen-reversed";
  s.janssenReversed.reason = "did not converge";
  s.bestFit = bestFitModel(s.janssen, s.vanelClement, s.janssenReversed);
  for (int i = 0; i <= 20; ++i) s.zeta.binEdges.push_back(i * 0.05);
  for (int i = 0; i < 20; ++i) {
    const double c = (i + 0.5) * 0.05;
    s.zeta.bulk.push_back(std::llround(900 * std::exp(-std::pow((c - 0.25) / 0.12, 2))));
    s.zeta.wall.push_back(std::llround(60 * std::exp(-std::pow((c - wallZeta) / 0.08, 2))));
    s.zeta.wallTop.push_back(std::llround(20 * std::exp(-std::pow((c - 0.4) / 0.2, 2))));
  }
  s.zeta.coulombBulk = 0.02;
  s.zeta.coulombWall = wallZeta > 0.9 ? 0.7 : 0.1;
  s.zeta.coulombWallTop = 0.05;
  s.kineticEnergyPerParticle = 1e-9;
  s.maxOverlap = 0.01;
  return s;
}

inline DisplacementResult displacement(const std::string& label, const std::string& from, const std::string& to,
                                       double v, bool relaxation) {
  DisplacementResult d;
  d.label = label;
  d.from = from;
  d.to = to;
  d.zInitialMin = 2;
  d.zInitialMax = 15;
  d.particles = 900;
  for (int i = 0; i <= 16; ++i) d.histogramEdges.push_back(-1 + i * 0.5);
  for (int i = 0; i < 16; ++i)
    d.histogramCounts.push_back(std::llround(800 * std::exp(-std::pow((i - 3) / 2.0, 2)) + (i > 8 ? 20 : 0)));
  for (int i = 0; i <= 5; ++i) d.rEdges.push_back(i * 1.0);
  for (int i = 0; i <= 8; ++i) d.zEdges.push_back(2 + i * 2.0);
  for (int j = 0; j < 8; ++j) {
    std::vector<double>& row = d.meanDz.emplace_back();
    std::vector<int64_t>& counts = d.mapCounts.emplace_back();
    for (int i = 0; i < 5; ++i) {
      const bool empty = i == 0 && j % 3 == 0;
      const double up = -0.2 + std::pow(i / 4.0, 3) * 100 * v;
      row.push_back(empty ? NAN : relaxation ? -0.05 - 0.1 * up : up);
      counts.push_back(empty ? 0 : 12);
    }
  }
  return d;
}

inline WallRunResult run(const std::string& label, double v, const std::string& tag, bool firstFitFails) {
  WallRunResult r;
  r.label = label;
  r.tag = tag;
  r.wallVelocity = v;
  r.moveTime = 100;
  r.moveDistance = 100 * v;
  r.relaxTime = 10;
  r.relaxedToThreshold = true;
  r.snapshots.push_back(snapshot("start", 0, 0, "snapshots/" + tag + "-start.csv", 20.0, 12, 4, !firstFitFails, 0.85));
  r.snapshots.push_back(snapshot("stop", 100, 100 * v, "snapshots/" + tag + "-stop.csv", 20.6, 8, 0.5, true, 0.98));
  r.snapshots.push_back(
      snapshot("relaxed", 110, 100 * v, "snapshots/" + tag + "-relaxed.csv", 20.5, 8.5, 0.2, true, 0.97));
  SeriesResult& se = r.series;
  for (int i = 0; i <= 60; ++i) {
    const double tt = i * 110.0 / 60;
    se.time.push_back(tt);
    se.wallDistance.push_back(v * std::min(tt, 100.0));
    const double d = se.wallDistance.back();
    se.apparentMass.push_back(0.55 - 0.25 * std::exp(-d / 0.3) * (d > 0) + 0.05 * (tt > 100));
    se.saturationStress.push_back(10 + 5 * (1 - std::exp(-d / 1.6)) + 3 * std::exp(-d / 0.05));
    se.height.push_back(20 + 0.03 * d);
    se.kineticEnergy.push_back(tt < 100 ? 1e-2 * v : 1e-2 * v * std::exp(-(tt - 100)));
    se.phase.push_back(tt <= 100 ? "move" : "relax");
  }
  r.displacements = {displacement("movement", "start", "stop", v, false),
                     displacement("relaxation", "stop", "relaxed", v, true)};
  return r;
}

// An upward sweep with two wall speeds; `pour` gives a pour study with no runs instead.
inline StudyResult study(const std::filesystem::path& dir, bool pour = false) {
  const double cylinder = 5.0;
  const SyntheticPacking p = makePacking(cylinder, 20.0);
  writeCsv(dir / "snapshots/packing.csv", p, 0.0, cylinder);
  StudyResult result;
  result.study = pour ? "pour" : "upward-sweep";
  result.preset = "quick";
  result.config = {{"packing", {{"radius", cylinder}, {"n", p.size()}}},
                   {"sweep", {{"speeds", {1e-2, 1e-3}}}},
                   {"note", "<b>escaped</b> & fine"}};
  result.complete = true;
  result.provenance = {"0.1.0", "abc1234", "Release", "2024-01-01T00:00:00Z", 2, "2024-01-01T00:01:00Z", 60.0, 1.5e6,
                       90000000, 0};
  result.packings = {PackingResult{0, 1, "snapshots/packing.state", static_cast<int64_t>(p.size()), 100, std::nullopt,
                                   snapshot("packing", 0, 0, "snapshots/packing.csv", 20.0, 12, 4, true, 0.85)}};
  if (!pour) {
    const double speeds[2] = {1e-2, 1e-3};
    for (int k = 0; k < 2; ++k) {
      const std::string tag = "run" + std::to_string(k);
      writeCsv(dir / ("snapshots/" + tag + "-start.csv"), p, 0.0, cylinder);
      writeCsv(dir / ("snapshots/" + tag + "-stop.csv"), p, 100 * speeds[k], cylinder);
      writeCsv(dir / ("snapshots/" + tag + "-relaxed.csv"), p, 100 * speeds[k] - 0.1, cylinder);
      result.runs.push_back(run(k == 0 ? "v_s=+1e-2" : "v_s=+1e-3", speeds[k], tag, k == 1));
      result.runReplica.push_back(0);
      result.summaries.push_back(runSummary(result.runs.back()));
    }
  }
  summarize(result);
  return result;
}

inline void write(const std::filesystem::path& dir, const StudyResult& result) {
  std::ofstream(dir / "result.json") << toJson(result).dump(1);
}

inline void writeStudy(const std::filesystem::path& dir, bool pour = false) { write(dir, study(dir, pour)); }

}  // namespace fixture
