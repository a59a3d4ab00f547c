// The packing poured by LAMMPS (`silodem export lammps --lammps-pour`, lammps_pour.h): the
// restart it writes gives the wall runs every contact's spring back, and the packing it pours
// is, statistically, the one silodem pours. Without `lmp` the tests say so and are skipped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "silodem/engine/simulation.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/lammps_deck.h"
#include "silodem/studies/lammps_dump.h"
#include "silodem/studies/lammps_import.h"
#include "silodem/studies/lammps_pour.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/study.h"
#include "lammps_support.h"

namespace fs = std::filesystem;
using namespace silodem;
using silodem::testing::freshDir;
using silodem::testing::haveLmp;
using silodem::testing::pouredPacking;
using silodem::testing::runLmp;
using silodem::testing::shortTinyRun;

namespace {

// A dump's data lines (after its ITEM: ATOMS or ITEM: ENTRIES header), sorted: two dumps of one
// state hold the same lines, whatever order the ranks wrote them in.
std::vector<std::string> dataLines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  bool data = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0 || line.rfind("ITEM: ENTRIES", 0) == 0) data = true;
    else if (data && !line.empty()) lines.push_back(line);
  }
  std::sort(lines.begin(), lines.end());
  return lines;
}

// A table of named columns (a dump's atoms, a snapshot CSV's grains), by the id column.
using Table = std::map<int64_t, std::map<std::string, double>>;

Table dumpAtoms(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> names;
  Table t;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS ", 0) == 0) {
      std::istringstream h(line.substr(12));
      for (std::string n; h >> n;) names.push_back(n);
    } else if (!names.empty()) {
      std::istringstream r(line);
      std::map<std::string, double> row;
      for (const std::string& n : names) r >> row[n];
      t[static_cast<int64_t>(row.at("id"))] = row;
    }
  }
  return t;
}

Table csvGrains(const fs::path& file, int64_t idOffset) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> names;
  std::getline(in, line);
  std::istringstream h(line);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  Table t;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::map<std::string, double> row;
    std::string v;
    for (const std::string& n : names) {
      std::getline(r, v, ',');
      row[n] = v == "true" ? 1.0 : v == "false" ? 0.0 : std::stod(v);
    }
    t[static_cast<int64_t>(row.at("id")) + idOffset] = row;
  }
  return t;
}

}  // namespace

TEST(LammpsPour, ThePlanIsFixPoursScheduleAtSilodemsRate) {
  // No LAMMPS needed: the schedule the deck writes, against fix pour's own formulas (a grain
  // released at the top at 1 d/tau reaches the rising bottom after t = v + sqrt(v^2 + 2 h)
  // with v = 1 + rise) and silodem's rate (40 grains a tau at R = 5 d, scaled to R = 3 d).
  const studies::StudyConfig cfg = shortTinyRun();
  const studies::LammpsPourPlan p = studies::lammpsPourPlan(cfg);
  EXPECT_NEAR(p.rate, 40 * 9.0 / 25, 1e-12);
  EXPECT_NEAR(p.rise, p.rate * (M_PI / 6) / (0.6 * M_PI * 9), 1e-12);
  const double v = 1 + p.rise, fall = -v + std::sqrt(v * v + 8);
  EXPECT_EQ(p.burstSteps, static_cast<int64_t>(fall / 1e-4 + 0.5));
  EXPECT_EQ(p.burstSteps, 17315) << "as LAMMPS printed it: \"25 every 17315 steps, 400 by step 259726\"";
  EXPECT_EQ(p.perBurst, 25);
  EXPECT_EQ(p.pourSteps, 259726);
  EXPECT_NEAR(p.insertedRate / p.rate, 1.0, 0.01) << "the rate asked for, to the rounding of a burst";
  // LAMMPS truncates vol * V_region / V_grain to the burst's count.
  const double regionVolume = M_PI * p.regionRadius * p.regionRadius * cfg.packing.insert_height;
  EXPECT_EQ(static_cast<int64_t>(p.volumeFraction * regionVolume / (M_PI / 6)), p.perBurst);
  // A rate whose bursts would fill the region is refused, naming the field.
  studies::StudyConfig fast = cfg;
  fast.packing.pour_rate = 400;
  try {
    studies::lammpsPourPlan(fast);
    ADD_FAILURE() << "a rate of 400 grains a tau was accepted";
  } catch (const studies::ConfigError& e) {
    EXPECT_EQ(e.field, "packing.pour_rate");
  }
}

TEST(LammpsPour, ThePouredPackingIsSilodemsWithinTheNoiseAndItsRestartKeepsEverySpring) {
  if (!haveLmp()) GTEST_SKIP() << "lmp not found (Debian's lammps, installed by build.sh)";
  const fs::path dir = freshDir("pour");
  const studies::StudyConfig cfg = shortTinyRun();
  studies::exportLammpsWithPour(cfg, dir.string(), {});
  const studies::LammpsManifest m =
      studies::lammpsManifestFromJson(nlohmann::json::parse(studies::readFile((dir / "manifest.json").string())));
  ASSERT_EQ(m.pouredBy, "lammps");
  ASSERT_EQ(m.packings.size(), 1u);
  ASSERT_EQ(m.runs.size(), 1u);
  EXPECT_FALSE(m.preload);
  EXPECT_EQ(m.runs[0].data, "pour0.restart");
  runLmp(dir, m.packings[0].pourInput, m.packings[0].pourLog);
  runLmp(dir, m.runs[0].input, m.runs[0].log);

  // The run's first dump (its setup, after read_restart) against the pour's last (a run 0 after
  // write_restart): the same positions, velocities, wall contacts and pair forces, to the last
  // digit. The model has gamma_t = 0, so a settled packing's tangential force is its spring
  // alone: without the springs in the restart every p4 would read 0 at the run's start.
  const fs::path poured = dir / m.packings[0].pourDumpDir, run = dir / m.runs[0].dumpDir;
  const std::vector<std::string> grainsEnd = dataLines(poured / "grains.dump"), grainsStart = dataLines(run / "grains.0.dump");
  const std::vector<std::string> pairsEnd = dataLines(poured / "pairs.dump"), pairsStart = dataLines(run / "pairs.0.dump");
  ASSERT_EQ(grainsEnd.size(), static_cast<size_t>(m.packings[0].nMobile + m.packings[0].nBase));
  EXPECT_EQ(grainsStart, grainsEnd) << "grains, wall contacts included";
  EXPECT_EQ(pairsStart, pairsEnd) << "pair contacts and their forces";
  const studies::LammpsPairs pairs = studies::readLammpsPairs((run / "pairs.0.dump").string());
  double ftMax = 0;
  for (double ft : pairs.ft) ftMax = std::max(ftMax, ft);
  EXPECT_GT(ftMax, 0.1) << "the springs are loaded (mg)";
  std::printf("%zu pair contacts, largest tangential force %.3f mg: the same at the pour's end and the run's start\n",
              pairs.ft.size(), ftMax);

  // The import's record of the pour, from its log.
  const studies::StudyResult imported =
      studies::studyResultFromJson(studies::importLammps(dir.string(), (dir / "imported").string(), {"t", "t", "t"}));
  ASSERT_EQ(imported.packings.size(), 1u);
  EXPECT_EQ(imported.provenance.pouredBy, "lammps");
  ASSERT_TRUE(imported.packings[0].pour.has_value());
  const studies::PourInfo& rec = *imported.packings[0].pour;
  const double rate = studies::lammpsPourPlan(cfg).rate;
  EXPECT_GE(rec.pourTime, (cfg.packing.n - 1) / rate * 0.99);
  EXPECT_LE(rec.pourTime, 2 * cfg.packing.n / rate + 50);
  EXPECT_GE(rec.settleTime, 0);
  EXPECT_LE(rec.kineticEnergy, cfg.packing.settle_threshold);
  EXPECT_EQ(rec.baseGrains, m.packings[0].nBase);

  // LAMMPS's own per-grain stress (stress/atom, kinetic and pair parts: stress x volume,
  // tension positive) against silodem's of the same state (the packing's CSV, 6 digits) for
  // the grains that touch no wall: the walls' forces are not in LAMMPS's. The normal components
  // only: LAMMPS's xy is sum (x_i - x_j) F_y / 2, not symmetrised, so it differs from silodem's
  // symmetric tensor by the grain's torque (measured: up to 0.37 mg/d^2 on a mobile grain of
  // this loosely settled pile, 4.7 on a fixed base grain, whose torques nothing balances).
  {
    const Table lammps = dumpAtoms(poured / "grains.dump");
    const Table ours = csvGrains(dir / "imported" / "snapshots" / "packing.csv", 1);
    ASSERT_EQ(lammps.size(), ours.size());
    const char* components[][2] = {{"c_st[1]", "s_xx"}, {"c_st[2]", "s_yy"}, {"c_st[3]", "s_zz"}};
    double largest = 0, worst = 0;
    int compared = 0;
    for (const auto& [id, row] : lammps) {
      if (row.at("f_side[1]") != 0 || row.at("f_floor[1]") != 0) continue;
      const double d = 2 * row.at("radius"), volume = M_PI / 6 * d * d * d;
      ++compared;
      for (const auto& c : components) {
        const double theirs = -row.at(c[0]) / volume, mine = ours.at(id).at(c[1]);
        largest = std::max(largest, std::fabs(mine));
        worst = std::max(worst, std::fabs(theirs - mine));
      }
    }
    std::printf("stress/atom (xx, yy, zz) of %d grains away from the walls: largest difference %.3g of the largest "
                "%.3g mg/d^2\n",
                compared, worst / largest, largest);
    EXPECT_GT(compared, 200);
    EXPECT_LE(worst, 2e-5 * largest) << "the CSV keeps 6 digits";
  }

  // Statistically: the LAMMPS packing against four silodem pours of the same config (seeds 1 to
  // 4; the LAMMPS pour has seed 1's base). Two pours differ by their insertions: the bound is
  // 4 standard deviations of silodem's spread, times sqrt(1 + 1/K) for one draw against a mean.
  const studies::SnapshotResult& theirs = imported.packings[0].snapshot;
  const int K = 4;
  std::vector<studies::SnapshotResult> ours;
  fs::create_directories(dir / "ours");
  for (int k = 0; k < K; ++k) {
    const studies::StudyConfig kCfg = studies::replicaConfig(cfg, k);
    Simulation sim(studies::sceneFor(kCfg));
    sim.loadState(pouredPacking(kCfg, dir / "cache", nullptr));
    ours.push_back(studies::takeSnapshot(sim, "packing", 0, 0, kCfg, {}, (dir / "ours" / "p.csv").string(), "p.csv")
                       .measured);
  }
  struct Quantity {
    const char* name;
    std::function<double(const studies::SnapshotResult&)> of;
  };
  // The top of the pile (the mean of its 10 highest grains) is set by how the last grains
  // arrive: fix pour inserts a burst of 25 grains, a layer of this silo, every 1.73 tau, where
  // silodem inserts 4 every 0.1 tau. silodem's four tops lie within 0.013 d of each other;
  // four LAMMPS pours (seeds 1 to 4, run by hand) gave 15.31, 15.22, 15.46 and 15.28 d, 0.11 d
  // lower on average with an sd of 0.10 d. The top is held to 0.3 d (3 of LAMMPS's sd); the
  // bulk and the stresses to silodem's own spread.
  const double heightGap = theirs.height - [&] {
    double h = 0;
    for (const auto& s : ours) h += s.height / K;
    return h;
  }();
  std::printf("height: LAMMPS %.4f d, %.4f d from silodem's mean\n", theirs.height, heightGap);
  EXPECT_LE(std::fabs(heightGap), 0.3) << "the top of the pile, d";
  const std::vector<Quantity> quantities = {
      {"packing fraction", [](const studies::SnapshotResult& s) { return s.packingFraction; }},
      {"apparent mass", [](const studies::SnapshotResult& s) { return s.apparentMass; }},
      {"saturation stress (mg/d^2)", [](const studies::SnapshotResult& s) { return s.saturationStress; }},
      {"Janssen kappa", [](const studies::SnapshotResult& s) { return s.janssen.kappa; }},
  };
  for (const Quantity& q : quantities) {
    double mean = 0, var = 0;
    for (const auto& s : ours) mean += q.of(s) / K;
    for (const auto& s : ours) var += (q.of(s) - mean) * (q.of(s) - mean) / (K - 1);
    const double sd = std::sqrt(var), value = q.of(theirs);
    std::string each;
    for (const auto& s : ours) each += " " + std::to_string(q.of(s));
    std::printf("%-28s silodem %.4f +- %.4f (sd of %d pours:%s), LAMMPS %.4f: %.2f sd\n", q.name, mean, sd, K,
                each.c_str(), value, std::fabs(value - mean) / sd);
    EXPECT_GT(sd, 0) << q.name << ": the pours must differ";
    EXPECT_LE(std::fabs(value - mean), 4 * sd * std::sqrt(1.0 + 1.0 / K)) << q.name;
  }
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}
