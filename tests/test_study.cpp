// Studies end to end: packing files round-trip exactly, a frictionless-wall packing at rest
// has the hydrostatic base stress, and tiny upward / downward sweeps show the paper's effect
// on the apparent mass, in JSON that validates against the documented schema.
#include <gtest/gtest.h>

#include <sstream>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "json_schema_check.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/coarse_grain.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/measurements.h"
#include "silodem/studies/pour.h"
#include "silodem/studies/results/study_result.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/study.h"
#include "silodem/studies/wall_run.h"

using namespace silodem;
using namespace silodem::studies;
namespace fs = std::filesystem;

namespace {

Simulation column(double muWall, int n, uint64_t seed) {
  SceneConfig c;
  c.cylinderRadius = 3;
  c.contact.mu_wall = muWall;
  return baseAndColumn(c, n, seed);
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silodem-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(PackingFile, SaveLoadContinueEqualsNotSaving) {
  Simulation a = column(0.5, 150, 21);
  ASSERT_TRUE(a.step(15000));
  const fs::path dir = tempDir("roundtrip");
  const std::string path = (dir / "p.state").string();
  saveStateFile(path, a.saveState(), {{"kind", "test"}});
  nlohmann::json header;
  const EngineState loaded = loadStateFile(path, header);
  EXPECT_EQ(header["kind"], "test");
  Simulation b(a.config());
  b.loadState(loaded);
  ASSERT_TRUE(a.step(10000));
  ASSERT_TRUE(b.step(10000));
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(0, std::memcmp(pa.pos.data(), pb.pos.data(), pa.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(pa.omega.data(), pb.omega.data(), pa.size() * sizeof(Vec3)));
  fs::remove_all(dir);
}

TEST(PackingFile, CorruptionIsRefused) {
  Simulation a = column(0.5, 50, 2);
  ASSERT_TRUE(a.step(100));
  std::string bytes = encodeState(a.saveState(), {{"kind", "test"}});
  nlohmann::json h;
  EXPECT_NO_THROW(decodeState(bytes, h, "ok"));
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_THROW(decodeState(flipped, h, "flipped"), StateFileError);
  EXPECT_THROW(decodeState(bytes.substr(0, bytes.size() - 9), h, "truncated"), StateFileError);
  EXPECT_THROW(decodeState("not a state", h, "junk"), StateFileError);
}

TEST(StressAtRest, FrictionlessWallGivesWeightPerAreaAtTheBase) {
  Simulation sim = column(0.0, 600, 4);
  ASSERT_TRUE(settle(sim, 1e-8, 80.0));
  const std::vector<ContactRecord> contacts = sim.contacts();
  const SnapshotView v = makeSnapshotView(sim.particles(), contacts, sim.config());
  const double top = baseTop(v);
  const Height h = pileHeight(v);
  // In a silo this narrow (28 grains a layer) the virial stress of one slab scatters from one
  // packing to another: +-10 % for 1 d slabs next to the layered rough base, +-3 % for 3 d
  // slabs. For the 6 d slab below, seeds 1 to 6 gave 0.966, 1.028, 0.988, 0.997, 0.989 and
  // 0.989 with the engine of 2026-11, and 1.010, 1.005, 1.003, 1.037, 0.997 and 0.978 with
  // the one that sums the same forces in spatial order (this test uses seed 4): a scatter of
  // about 2 % from packing to packing, so the bound is 5 %; the means are within 1 % of 1. The slab starts 1 d above the base top,
  // clear of the base grains, whose halves of the contact virial belong to no slab.
  StressProfileOptions o;
  o.slabThickness = 6;
  const StressProfile sp = stressProfile(v, top + 1.0, h.z0, o);
  ASSERT_GT(sp.z.size(), 2u);
  // With no wall friction a slab carries the weight of every grain above it, spread over the
  // cross-section; the slab average is the value at its mid-plane (the load is linear in z).
  double above = 0;
  for (size_t i = 0; i < sim.particles().size(); ++i)
    if (!sim.particles().immobile[i] && sim.particles().pos[i].z > sp.z[0]) above += sim.particles().mass[i];
  EXPECT_NEAR(sp.sigmaZZ[0] / (above / (M_PI * 9.0)), 1.0, 0.05);
  EXPECT_NEAR(apparentMass(v).value, 1.0, 0.02);
}

TEST(CoarseGrainedStress, CrossSectionMeanFollowsTheSlabProfileOfASettledPile) {
  // A disordered pile with wall friction (a Janssen-like profile, not linear in depth): the
  // coarse-grained sigma_zz averaged over the cross-section and over the grid rows inside a
  // slab is the slab profile, up to what the kernel and the branches carry across the slab's
  // faces. In a silo this narrow (28 grains a layer) the slab profile of 2 d slabs itself
  // alternates by a few per cent with the layering, which the field smooths. Seeds 1 to 4 gave
  // at most 4.8 to 8.5 % in a slab (w = 0.5 d, 2 d slabs) and 2.3 to 5.5 % (w = 1 d, 3 d
  // slabs): the bounds are 12 % and 8 %. Over the whole bulk the faces inside cancel and only
  // the two outer ones remain: 0.01 to 1.1 % (bound 2 %). A missing factor, a wrong ring
  // volume or a branch integrated over half its length would be off by far more.
  Simulation sim = column(0.5, 600, 4);
  ASSERT_TRUE(settle(sim, 1e-8, 80.0));
  const std::vector<ContactRecord> contacts = sim.contacts();
  const SnapshotView v = makeSnapshotView(sim.particles(), contacts, sim.config());
  const double top = baseTop(v);
  const Height h = pileHeight(v);
  struct Case {
    double w, slab, perSlab;
  };
  for (const Case& cs : {Case{0.5, 2.0, 0.12}, Case{1.0, 3.0, 0.08}}) {
    StressProfileOptions o;
    o.slabThickness = cs.slab;
    const StressProfile sp = stressProfile(v, top + 1.0, h.z0, o);
    const CoarseGrainedResult c = coarseGrain(v, {cs.w, 0.25});
    const double dr = c.r[1] - c.r[0], R = v.cylinderRadius;
    int compared = 0;
    double worst = 0, fieldSum = 0, profileSum = 0;
    for (size_t k = 0; k < sp.z.size(); ++k) {
      const double zLo = sp.z[k] - cs.slab / 2, zHi = sp.z[k] + cs.slab / 2;
      if (zHi > h.z0 - 2.0) break;  // the loose surface layer
      double mean = 0;
      int rows = 0;
      for (size_t l = 0; l < c.z.size(); ++l) {
        if (c.z[l] < zLo || c.z[l] >= zHi) continue;
        double sum = 0;
        for (size_t q = 0; q < c.r.size(); ++q) sum += c.sigmaZZ[l][q] * 2 * M_PI * c.r[q] * dr;
        mean += sum / (M_PI * R * R);
        ++rows;
      }
      ASSERT_GT(rows, 0);
      mean /= rows;
      const double rel = std::fabs(mean / sp.sigmaZZ[k] - 1);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, cs.perSlab) << "w " << cs.w << " slab " << cs.slab << " at z " << sp.z[k] << ": field " << mean
                                 << ", profile " << sp.sigmaZZ[k];
      fieldSum += mean;
      profileSum += sp.sigmaZZ[k];
      ++compared;
    }
    EXPECT_GE(compared, 4) << "w " << cs.w;
    EXPECT_NEAR(fieldSum / profileSum, 1.0, 0.02) << "w " << cs.w;
    std::printf("w = %g d, slabs of %g d: %d slabs, largest relative difference %.4f, over the bulk %.5f\n", cs.w,
                cs.slab, compared, worst, fieldSum / profileSum - 1);
  }
}

class TinySweeps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { cache_ = tempDir("cache"); }
  static void TearDownTestSuite() { fs::remove_all(cache_); }
  static nlohmann::json run(const std::string& study) {
    const ResolvedConfig rc = resolveConfig(study, "tiny", "", {});
    StudyOptions o;
    o.outDir = (cache_ / study).string();
    o.packingCache = cache_.string();
    o.provenance = {"test", "test", "test"};
    return runStudy(rc.config, o);
  }
  static void checkSchema(const nlohmann::json& r) {
    const nlohmann::json schema =
        nlohmann::json::parse(readFile(std::string(SILODEM_SOURCE_DIR) + "/studies/result.schema.json"));
    const std::vector<std::string> errors = silodem::testing::validateAgainst(r, schema);
    for (const std::string& e : errors) ADD_FAILURE() << e;
    // What is on disk is what was returned.
    EXPECT_EQ(r, nlohmann::json::parse(readFile(r["config"]["study"].get<std::string>() == "upward-sweep"
                                                    ? (cache_ / "upward-sweep" / "result.json").string()
                                                    : (cache_ / "downward-sweep" / "result.json").string())));
  }
  static double snapValue(const nlohmann::json& run, const std::string& label, const char* key) {
    for (const auto& s : run["snapshots"])
      if (s["label"] == label) return s[key]["value"].get<double>();
    return NAN;
  }
  static fs::path cache_;
};
fs::path TinySweeps::cache_;

TEST_F(TinySweeps, UpwardWallLowersTheApparentMass) {
  const nlohmann::json r = run("upward-sweep");
  checkSchema(r);
  ASSERT_EQ(r["runs"].size(), 1u);
  const nlohmann::json& run0 = r["runs"][0];
  const double start = snapValue(run0, "start", "apparent_mass");
  const double stop = snapValue(run0, "stop", "apparent_mass");
  EXPECT_LT(stop, start - 0.05) << "start " << start << " stop " << stop;
  EXPECT_TRUE(r["complete"].get<bool>());
  EXPECT_TRUE(fs::exists(cache_ / "upward-sweep" / run0["snapshots"][0]["particles_file"].get<std::string>()));

  // Each snapshot's grains carry their motion and stress, and its contact network lies beside
  // it: one row a contact, every pair with a partner, every force compressive.
  const std::string csv = (cache_ / "upward-sweep" / run0["snapshots"][1]["particles_file"].get<std::string>()).string();
  std::ifstream grains(csv);
  std::string header;
  std::getline(grains, header);
  EXPECT_EQ(header, "id,x,y,z,radius,immobile,z_initial,vx,vy,vz,wx,wy,wz,s_xx,s_yy,s_zz,s_xy,s_xz,s_yz");
  std::size_t nGrains = 0;
  std::map<long long, bool> fixed;  // by id
  for (std::string line; std::getline(grains, line); ++nGrains) {
    std::stringstream cells(line);
    std::vector<std::string> c;
    for (std::string cell; std::getline(cells, cell, ',');) c.push_back(cell);
    ASSERT_EQ(c.size(), 19u) << line;
    fixed[std::stoll(c[0])] = c[5] == "1";
  }
  std::ifstream contacts(contactCsvPath(csv));
  ASSERT_TRUE(contacts.good()) << contactCsvPath(csv);
  std::getline(contacts, header);
  EXPECT_EQ(header, "id_i,id_j,kind,x_i,y_i,z_i,x_j,y_j,z_j,fx,fy,fz,fn,ft,zeta,overlap");
  std::size_t rows = 0, pairs = 0, walls = 0, bases = 0;
  for (std::string line; std::getline(contacts, line); ++rows) {
    std::stringstream cells(line);
    std::vector<std::string> c;
    for (std::string cell; std::getline(cells, cell, ',');) c.push_back(cell);
    ASSERT_EQ(c.size(), 16u) << line;
    if (c[2] == "pair" || c[2] == "base") {
      ++pairs;
      bases += c[2] == "base";
      ASSERT_TRUE(fixed.count(std::stoll(c[0])) && fixed.count(std::stoll(c[1]))) << line;
      // A base contact has a fixed grain at one end; a pair none.
      EXPECT_EQ(fixed[std::stoll(c[0])] || fixed[std::stoll(c[1])], c[2] == "base") << line;
    } else {
      ++walls;
      EXPECT_EQ(c[1], "-1") << line;
    }
    EXPECT_GT(std::stod(c[12]), 0.0) << line;  // F_n
    EXPECT_GT(std::stod(c[15]), 0.0) << line;  // overlap
  }
  EXPECT_GT(pairs, nGrains);  // a settled pile: more than one contact a grain
  EXPECT_GT(walls, 10u);
  EXPECT_GT(bases, 10u);  // the base carries the pile through these
  EXPECT_GT(rows, nGrains);
}

TEST_F(TinySweeps, DownwardWallRaisesTheApparentMass) {
  const nlohmann::json r = run("downward-sweep");
  checkSchema(r);
  const nlohmann::json& run0 = r["runs"][0];
  const double start = snapValue(run0, "start", "apparent_mass");
  const double stop = snapValue(run0, "stop", "apparent_mass");
  EXPECT_GT(stop, start + 0.05) << "start " << start << " stop " << stop;
}

// K replicas: K pours seeded seed .. seed + K - 1, every wall program on each; replica 0 is the
// single-replica study exactly, and the summary is the statistics of the per-replica values.
TEST_F(TinySweeps, ReplicasArePoursOfTheNextSeedsAndTheSummaryTheirStatistics) {
  const nlohmann::json one = run("upward-sweep");
  ResolvedConfig rc = resolveConfig("upward-sweep", "tiny", "", {});
  rc.config.packing.replicas = 2;
  StudyOptions o;
  o.outDir = (cache_ / "replicas").string();
  o.packingCache = cache_.string();
  o.provenance = {"test", "test", "test"};
  const StudyResult r = studyResultFromJson(runStudy(rc.config, o));
  ASSERT_EQ(r.replicas, 2);
  ASSERT_EQ(r.packings.size(), 2u);
  EXPECT_EQ(r.packings[0].seed, rc.config.packing.seed);
  EXPECT_EQ(r.packings[1].seed, rc.config.packing.seed + 1);
  EXPECT_NE(r.packings[0].file, r.packings[1].file);
  const size_t speeds = rc.config.sweep.speeds.size();
  ASSERT_EQ(r.runs.size(), 2 * speeds);
  EXPECT_EQ(r.runReplica, (std::vector<int>{0, 1}));
  // Replica 0 is the one-replica study's run, number for number.
  EXPECT_EQ(toJson(r.runs[0]).dump(), toJson(wallRunFromJson(one["runs"][0])).dump());
  // The two packings differ, and the summary is their mean and standard error.
  const double a = r.summaries[0].finalSaturationStress, b = r.summaries[1].finalSaturationStress;
  EXPECT_NE(a, b);
  ASSERT_EQ(r.speeds.size(), speeds);
  const ReplicaStat& s = r.speeds[0][&RunSummary::finalSaturationStress];
  EXPECT_EQ(s.count, 2);
  EXPECT_DOUBLE_EQ(s.mean, (a + b) / 2);
  EXPECT_NEAR(s.sem, std::fabs(a - b) / 2, 1e-12 * std::fabs(a));
  EXPECT_EQ(r.bands[0].wallDistance.size(), r.bands[0].saturationMean.size());
  EXPECT_GT(r.bands[0].wallDistance.size(), 1u);
  EXPECT_TRUE(fs::exists(cache_ / "replicas" / "snapshots" / "replica1-packing.csv"));
}

// The progress line of a settle or relax carries the kinetic energy of its last check, since
// those phases end on it, mostly long before their time bound; the other phases carry none.
TEST(Progress, SettleAndRelaxReportTheirLastKineticEnergy) {
  const StudyConfig cfg = resolveConfig("upward-sweep", "tiny", "", {}).config;
  std::vector<Progress> seen;
  RunControl control;
  control.progressInterval = 0;
  control.progress = [&](const Progress& p) { seen.push_back(p); };
  const PourResult pour = pourPacking(cfg, control);
  int settles = 0;
  for (const Progress& p : seen) {
    if (p.phase == "settle") {
      ++settles;
      // A report follows a check that did not end the settle.
      EXPECT_GT(p.kineticEnergy, cfg.packing.settle_threshold) << "at t = " << p.simTime;
    } else {
      EXPECT_LT(p.kineticEnergy, 0) << p.phase;
    }
  }
  EXPECT_GT(settles, 0);
  EXPECT_LE(pour.kineticEnergy, cfg.packing.settle_threshold);

  seen.clear();
  const fs::path dir = tempDir("progress");
  fs::create_directories(dir / "snapshots");
  runWall(cfg, pour.state, cfg.sweep.speeds.at(0), dir.string(), "run0", control);
  int relaxes = 0;
  for (const Progress& p : seen) {
    if (p.phase.rfind("relax", 0) == 0) {
      ++relaxes;
      EXPECT_GT(p.kineticEnergy, cfg.sweep.relax_threshold) << "at t = " << p.simTime;
    } else {
      EXPECT_LT(p.kineticEnergy, 0) << p.phase;
    }
  }
  EXPECT_GT(relaxes, 0);
  fs::remove_all(dir);
}
