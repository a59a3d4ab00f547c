#pragma once
// A tiny but complete study result folder (studies/SCHEMA.md, version 1), written by the tests:
// result.json with a packing snapshot, runs with snapshots, series, displacements and a summary,
// and the particle CSVs. Numbers are synthetic but shaped like the paper's.

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_fixture.h"

namespace fixture {

using nlohmann::json;

inline json q(double v, const std::string& unit) { return {{"value", v}, {"unit", unit}}; }
inline json qa(const std::vector<double>& v, const std::string& unit) { return {{"values", v}, {"unit", unit}}; }

inline double janssen(double depth, double rho, double l) { return rho * l * (1 - std::exp(-depth / l)); }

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

inline json fitJson(bool ok, double l, double a, double z0, bool vc) {
  if (!ok) return {{"ok", false}, {"reason", "did not converge"}};
  json f = {{"ok", true}, {"l", q(l, "d")}, {"l_err", q(0.3, "d")}, {"kappa", q(5.0 / (2 * 0.5 * l), "1")},
            {"kappa_err", q(0.01, "1")}, {"rms_residual", q(0.2, "mg/d^2")}, {"depth_range", {0.0, z0 - 2}},
            {"z0", q(z0, "d")}, {"rho", q(0.6, "m/d^3")}};
  if (vc) {
    f["a"] = q(a, "d");
    f["a_err"] = q(0.2, "d");
  }
  return f;
}

inline json snapshotJson(const std::string& label, double t, double wall, const std::string& file, double z0,
                         double l, double a, bool janssenOk, double wallZeta) {
  std::vector<double> z, szz, srr;
  for (double zz = 2.5; zz < z0; zz += 1.0) {
    const double depth = z0 - zz;
    const double s = depth < a ? 0.6 * depth : 0.6 * (a + l * (1 - std::exp(-(depth - a) / l)));
    z.push_back(zz);
    szz.push_back(s + 0.15 * std::sin(zz));
    srr.push_back(0.5 * s);
  }
  std::vector<double> edges, bulk, w, top;
  for (int i = 0; i <= 20; ++i) edges.push_back(i * 0.05);
  for (int i = 0; i < 20; ++i) {
    const double c = (i + 0.5) * 0.05;
    bulk.push_back(std::round(900 * std::exp(-std::pow((c - 0.25) / 0.12, 2))));
    w.push_back(std::round(60 * std::exp(-std::pow((c - wallZeta) / 0.08, 2))));
    top.push_back(std::round(20 * std::exp(-std::pow((c - 0.4) / 0.2, 2))));
  }
  return {{"label", label},
          {"time", q(t, "tau")},
          {"wall_distance", q(wall, "d")},
          {"particles_file", file},
          {"height", q(z0, "d")},
          {"height_definition", "mean top layer"},
          {"packing_fraction", q(0.6, "1")},
          {"density", q(0.6 * 6 / M_PI, "m/d^3")},
          {"stress_profile",
           {{"z", qa(z, "d")}, {"sigma_zz", qa(szz, "mg/d^2")}, {"sigma_rr", qa(srr, "mg/d^2")},
            {"slab_thickness", q(1.0, "d")}, {"method", "virial-slab"}}},
          {"saturation_stress", q(0.6 * (a + l), "mg/d^2")},
          {"apparent_mass", q(0.4, "1")},
          {"janssen", fitJson(janssenOk, l, a, z0, false)},
          {"vanel_clement", fitJson(true, l, a, z0, true)},
          {"zeta",
           {{"bin_edges", qa(edges, "1")}, {"bulk", bulk}, {"wall", w}, {"wall_top", top},
            {"regions", {{"bulk_r_max", 3.0}}},
            {"coulomb_fraction", {{"bulk", 0.02}, {"wall", wallZeta > 0.9 ? 0.7 : 0.1}, {"wall_top", 0.05}}}}}};
}

inline json runJson(const std::string& label, double v, const std::string& tag, bool firstFitFails) {
  json snaps = json::array();
  snaps.push_back(snapshotJson("start", 0, 0, "snapshots/" + tag + "-start.csv", 20.0, 12, 4, !firstFitFails, 0.85));
  snaps.push_back(snapshotJson("stop", 100, 100 * v, "snapshots/" + tag + "-stop.csv", 20.6, 8, 0.5, true, 0.98));
  snaps.push_back(snapshotJson("relaxed", 110, 100 * v, "snapshots/" + tag + "-relaxed.csv", 20.5, 8.5, 0.2, true, 0.97));
  std::vector<double> t, wd, am, sat, h, ke;
  std::vector<std::string> phase;
  for (int i = 0; i <= 60; ++i) {
    const double tt = i * 110.0 / 60;
    t.push_back(tt);
    wd.push_back(v * std::min(tt, 100.0));
    const double d = wd.back();
    am.push_back(0.55 - 0.25 * std::exp(-d / 0.3) * (d > 0) + 0.05 * (tt > 100));
    sat.push_back(10 + 5 * (1 - std::exp(-d / 1.6)) + 3 * std::exp(-d / 0.05));
    h.push_back(20 + 0.03 * d);
    ke.push_back(tt < 100 ? 1e-2 * v : 1e-2 * v * std::exp(-(tt - 100)));
    phase.push_back(tt <= 100 ? "move" : "relax");
  }
  std::vector<double> hEdges, hCounts, rEdges, zEdges;
  for (int i = 0; i <= 16; ++i) hEdges.push_back(-1 + i * 0.5);
  for (int i = 0; i < 16; ++i) hCounts.push_back(std::round(800 * std::exp(-std::pow((i - 3) / 2.0, 2)) + (i > 8 ? 20 : 0)));
  for (int i = 0; i <= 5; ++i) rEdges.push_back(i * 1.0);
  for (int i = 0; i <= 8; ++i) zEdges.push_back(2 + i * 2.0);
  json map = json::array();
  for (int j = 0; j < 8; ++j) {
    json row = json::array();
    for (int i = 0; i < 5; ++i) {
      if (i == 0 && j % 3 == 0)
        row.push_back(nullptr);  // an empty bin
      else
        row.push_back(-0.2 + std::pow(i / 4.0, 3) * 100 * v);
    }
    map.push_back(row);
  }
  json relaxMap = map;
  for (auto& row : relaxMap)
    for (auto& c : row)
      if (c.is_number()) c = -0.05 - 0.1 * c.get<double>();
  return {{"label", label},
          {"wall_velocity", q(v, "d/tau")},
          {"move_time", q(100, "tau")},
          {"move_distance", q(100 * v, "d")},
          {"snapshots", snaps},
          {"series",
           {{"time", qa(t, "tau")}, {"wall_distance", qa(wd, "d")}, {"apparent_mass", qa(am, "1")},
            {"saturation_stress", qa(sat, "mg/d^2")}, {"height", qa(h, "d")}, {"kinetic_energy", qa(ke, "mgd")}, {"phase", phase}}},
          {"displacements",
           {{{"label", "movement"}, {"from", "start"}, {"to", "stop"},
             {"histogram", {{"bin_edges", qa(hEdges, "d")}, {"counts", hCounts}}},
             {"map", {{"r_edges", qa(rEdges, "d")}, {"z_edges", qa(zEdges, "d")}, {"mean_dz", {{"values", map}, {"unit", "d"}}}}},
             {"selection", {{"z_initial_min", q(2, "d")}}}},
            {{"label", "relaxation"}, {"from", "stop"}, {"to", "relaxed"},
             {"histogram", {{"bin_edges", qa(hEdges, "d")}, {"counts", hCounts}}},
             {"map", {{"r_edges", qa(rEdges, "d")}, {"z_edges", qa(zEdges, "d")}, {"mean_dz", relaxMap}}},
             {"selection", {}}}}}};
}

// An upward sweep with two wall speeds; `pour` gives a pour study with no runs instead.
inline void writeStudy(const std::filesystem::path& dir, bool pour = false) {
  const double cylinder = 5.0;
  const SyntheticPacking p = makePacking(cylinder, 20.0);
  writeCsv(dir / "snapshots/packing.csv", p, 0.0, cylinder);
  json runs = json::array(), summaryRuns = json::array();
  if (!pour) {
    const double speeds[2] = {1e-2, 1e-3};
    for (int k = 0; k < 2; ++k) {
      const std::string tag = "run" + std::to_string(k);
      writeCsv(dir / ("snapshots/" + tag + "-start.csv"), p, 0.0, cylinder);
      writeCsv(dir / ("snapshots/" + tag + "-stop.csv"), p, 100 * speeds[k], cylinder);
      writeCsv(dir / ("snapshots/" + tag + "-relaxed.csv"), p, 100 * speeds[k] - 0.1, cylinder);
      runs.push_back(runJson(k == 0 ? "v_s=+1e-2" : "v_s=+1e-3", speeds[k], tag, k == 1));
      summaryRuns.push_back({{"label", k == 0 ? "v_s=+1e-2" : "v_s=+1e-3"},
                             {"wall_velocity", q(speeds[k], "d/tau")},
                             {"initial_saturation_stress", q(14.0, "mg/d^2")},
                             {"stop_saturation_stress", q(13.0, "mg/d^2")},
                             {"final_apparent_mass", q(0.45, "1")},
                             {"min_saturation_stress", q(11.0 + k, "mg/d^2")},
                             {"min_saturation_wall_distance", q(0.3, "d")},
                             {"final_saturation_stress", q(15.0 - 2 * k, "mg/d^2")},
                             {"final_kappa", q(0.4 + 0.05 * k, "1")},
                             {"final_l", q(12.5 - k, "d")},
                             {"height_change_percent", q(3.7 - 3 * k, "1")}});
    }
  }
  json result = {
      {"schema_version", 1},
      {"study", pour ? "pour" : "upward-sweep"},
      {"preset", "quick"},
      {"config", {{"packing", {{"radius", cylinder}, {"n", p.size()}}}, {"sweep", {{"speeds", {1e-2, 1e-3}}}},
                  {"note", "<b>escaped</b> & fine"}}},
      {"provenance", {{"version", "0.1.0"}, {"commit", "abc1234"}, {"build_type", "Release"}, {"threads", 2},
                      {"start_time", "2024-01-01T00:00:00Z"}, {"end_time", "2024-01-01T00:01:00Z"},
                      {"wall_seconds", 60.0}, {"particle_steps_per_second", 1.5e6}}},
      {"packing", {{"n_mobile", p.size()}, {"n_base", 100}, {"file", "snapshots/packing.csv"},
                   {"snapshot", snapshotJson("packing", 0, 0, "snapshots/packing.csv", 20.0, 12, 4, true, 0.85)}}},
      {"runs", runs},
      {"summary", {{"runs", summaryRuns},
                   {"initial", {{"saturation_stress", q(14.0, "mg/d^2")}, {"height", q(20.0, "d")},
                                {"vanel_clement", fitJson(true, 12, 4, 20, true)},
                                {"janssen", fitJson(false, 0, 0, 0, false)}}}}}};
  std::ofstream(dir / "result.json") << result.dump(1);
}

}  // namespace fixture
