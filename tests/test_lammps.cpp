// silodem against an independent implementation of the same contact model: LAMMPS's
// gran/hooke/history pair style and wall/gran fixes (Debian's `lammps`, which build.sh
// installs). A small scene of 49 grains, pressed together, against the floor and the side
// wall, with random velocities and spins so that the tangential springs load and slip, is
// stepped by both codes from the same state; after the steps every grain's position, force and
// torque must agree to round-off. Without `lmp` the test says so and is skipped.
//
// What this found: a grain added in contact (Simulation::addParticle) starts with its weight as
// its force, so silodem's first half kick leaves its contacts out, where LAMMPS computes the
// forces before the first step. The studies never add a grain in contact (the pour inserts
// them apart, the base grains are fixed), so no study is affected; Simulation::refreshForces()
// now computes them as LAMMPS's setup does, and the check below compares those first.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include "silodem/engine/simulation.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/lammps_deck.h"
#include "silodem/studies/lammps_dump.h"
#include "silodem/studies/lammps_import.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/wall_run.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/state_file.h"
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

constexpr double kPi = 3.14159265358979323846;

struct Grain {
  Vec3 pos, vel, omega;
};

// Seven stacked layers of a centre grain and a ring of six, each 0.999 d from its neighbours,
// so that every contact overlaps by 1e-3 d (less the jitter), the bottom layer presses on the
// floor and the rings on the side wall.
std::vector<Grain> scene(double& radius) {
  const double a = 0.5, spacing = 0.999;
  radius = spacing + a - 5e-4;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-2e-4, 2e-4), v(-0.05, 0.05), w(-0.5, 0.5);
  std::vector<Grain> g;
  for (int layer = 0; layer < 7; ++layer) {
    const double z = a - 5e-4 + spacing * layer;
    for (int k = -1; k < 6; ++k) {
      Vec3 p{0, 0, z};
      if (k >= 0) p = {spacing * std::cos(kPi / 3 * k), spacing * std::sin(kPi / 3 * k), z};
      g.push_back({{p.x + jitter(rng), p.y + jitter(rng), p.z + jitter(rng)}, {v(rng), v(rng), v(rng)},
                   {w(rng), w(rng), w(rng)}});
    }
  }
  return g;
}

std::string number(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

struct Dumped {
  Vec3 pos, force, torque;
};

// The LAMMPS dump "id x y z fx fy fz tqx tqy tqz", by id.
std::map<int, Dumped> readDump(const fs::path& file) {
  std::ifstream in(file);
  std::map<int, Dumped> out;
  std::string line;
  bool atoms = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      atoms = true;
      continue;
    }
    if (!atoms || line.empty()) continue;
    std::istringstream s(line);
    int id;
    Dumped d;
    s >> id >> d.pos.x >> d.pos.y >> d.pos.z >> d.force.x >> d.force.y >> d.force.z >> d.torque.x >> d.torque.y >>
        d.torque.z;
    if (s) out[id] = d;
  }
  return out;
}

}  // namespace

TEST(Lammps, ASheardSceneHasTheSameForcesAndTorquesAsInLammps) {
  if (!haveLmp())
    GTEST_SKIP() << "lmp not found (Debian's lammps, installed by build.sh): silodem was not checked against LAMMPS";
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("silodem-lammps-" + std::to_string(rd()));
  fs::create_directories(dir);

  double radius = 0;
  const std::vector<Grain> grains = scene(radius);
  SceneConfig c;
  c.cylinderRadius = radius;
  c.hasFloor = true;
  c.floorZ = 0;
  const ContactParams& m = c.contact;
  const double mass = 1.0, a = 0.5;
  Simulation sim(c);
  for (const Grain& g : grains) sim.addParticle(g.pos, a, mass, false, g.vel, g.omega);

  // The same state as a LAMMPS data file: type 1 grains of diameter 1 and the density of mass 1.
  {
    std::ofstream f(dir / "scene.data");
    f << "silodem force cross-check\n\n" << grains.size() << " atoms\n1 atom types\n\n"
      << "-3 3 xlo xhi\n-3 3 ylo yhi\n-1 12 zlo zhi\n\nAtoms # sphere\n\n";
    const double density = mass / (kPi / 6.0);
    for (size_t i = 0; i < grains.size(); ++i)
      f << i + 1 << " 1 1 " << number(density) << " " << number(grains[i].pos.x) << " " << number(grains[i].pos.y)
        << " " << number(grains[i].pos.z) << "\n";
    f << "\nVelocities\n\n";
    for (size_t i = 0; i < grains.size(); ++i)
      f << i + 1 << " " << number(grains[i].vel.x) << " " << number(grains[i].vel.y) << " " << number(grains[i].vel.z)
        << " " << number(grains[i].omega.x) << " " << number(grains[i].omega.y) << " " << number(grains[i].omega.z)
        << "\n";
  }
  const int steps = 400;
  const std::string law = number(m.kn) + " " + number(m.kt) + " " + number(m.gamma_n) + " " + number(m.gamma_t) + " " +
                          number(m.mu) + " 0";
  const std::string wallLaw = number(m.kn) + " " + number(m.kt) + " " + number(m.gamma_n) + " " +
                              number(m.gamma_t) + " " + number(m.mu_wall) + " 0";
  {
    std::ofstream f(dir / "in.check");
    f << "units lj\natom_style sphere\ndimension 3\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
      << "read_data scene.data\nneighbor " << number(c.skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
      << "pair_style gran/hooke/history " << law << "\npair_coeff * *\ntimestep " << number(c.dt) << "\n"
      << "fix integrate all nve/sphere\nfix g all gravity 1.0 vector 0 0 -1\n"
      << "fix floor all wall/gran hooke/history " << wallLaw << " zplane 0.0 NULL\n"
      << "fix side all wall/gran hooke/history " << wallLaw << " zcylinder " << number(radius) << "\n"
      << "thermo 100\nrun 0\n"
      << "write_dump all custom setup.dump id x y z fx fy fz tqx tqy tqz modify format float %.17g\n"
      << "run " << steps << "\n"
      << "write_dump all custom forces.dump id x y z fx fy fz tqx tqy tqz modify format float %.17g\n";
  }
  const std::string cmd = "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 lmp -in in.check -log log.lammps -screen none";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "lmp failed; see " << (dir / "log.lammps");
  const std::map<int, Dumped> setup = readDump(dir / "setup.dump");
  const std::map<int, Dumped> lmp = readDump(dir / "forces.dump");
  ASSERT_EQ(setup.size(), grains.size());
  ASSERT_EQ(lmp.size(), grains.size());

  // The setup: silodem's forces of the state (refreshForces) against LAMMPS's `run 0`.
  sim.refreshForces();
  {
    const ParticleArrays& q = sim.particles();
    double fMax = 0, tMax = 0, dF = 0, dT = 0;
    for (size_t i = 0; i < q.size(); ++i) {
      const Dumped& d = setup.at(static_cast<int>(i) + 1);
      fMax = std::max(fMax, norm(d.force));
      tMax = std::max(tMax, norm(d.torque));
      dF = std::max(dF, norm(q.force[i] - d.force));
      dT = std::max(dT, norm(q.torque[i] - d.torque));
    }
    // The springs start at zero and the setup does not advance them (nor does refreshForces),
    // and gamma_t = 0: no tangential force and no torque yet.
    EXPECT_GT(fMax, 10.0);
    EXPECT_LT(dF, 1e-12 * fMax) << "setup forces";
    EXPECT_LT(dT, 1e-12 * std::max(tMax, 1.0)) << "setup torques";
  }
  ASSERT_TRUE(sim.step(steps));
  const ParticleArrays& p = sim.particles();
  double fScale = 0, tScale = 0, slipping = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    fScale = std::max(fScale, norm(p.force[i]));
    tScale = std::max(tScale, norm(p.torque[i]));
  }
  for (const ContactRecord& ct : sim.contacts()) slipping += ct.ft >= 0.999 * (ct.j < 0 ? m.mu_wall : m.mu) * ct.fn;
  // The scene must test what it is for: loaded contacts, torques, some at the Coulomb limit.
  EXPECT_GT(fScale, 10.0);
  EXPECT_GT(tScale, 0.1);
  EXPECT_GT(slipping, 0);
  double dPos = 0, dForce = 0, dTorque = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Dumped& d = lmp.at(static_cast<int>(i) + 1);
    dPos = std::max(dPos, norm(p.pos[i] - d.pos));
    dForce = std::max(dForce, norm(p.force[i] - d.force));
    dTorque = std::max(dTorque, norm(p.torque[i] - d.torque));
  }
  std::printf("after %d steps: max |dx| = %.3g d, max |dF| / max |F| = %.3g, max |dT| / max |T| = %.3g; "
              "%g contacts at the Coulomb limit\n", steps, dPos, dForce / fScale, dTorque / tScale, slipping);
  // Round-off only: the two codes sum forces in different orders, a relative 1e-16 a step that
  // the stiff contacts grow over the steps.
  EXPECT_LT(dPos, 1e-12);
  EXPECT_LT(dForce, 1e-9 * fScale);
  EXPECT_LT(dTorque, 1e-9 * tScale);
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}

// ---- the exported deck (silodem export lammps) ---------------------------------------------

namespace {

// A state as a LAMMPS data file has it: no tangential springs.
EngineState withoutSprings(EngineState st) {
  st.pairSprings.clear();
  for (Vec3& s : st.sideWallSprings) s = {};
  for (Vec3& s : st.floorSprings) s = {};
  return st;
}


}  // namespace

TEST(LammpsDeck, AnExportedRunStepsAsSilodemStepsTheSameState) {
  // The whole deck against the engine: the packing as the data file has it (no springs, which a
  // data file cannot hold: --no-preload), the model, the frozen base and its excluded pairs,
  // the floor, the side wall moving at v_s and stopping, stepped by both codes. Every grain must
  // stay where silodem puts it, to round-off, through the move, the stop and the relaxation:
  // a parameter, a wall convention or a mass of the base that differed would show at once
  // (one step more of wall velocity moved the grains by 2e-5 d by the end).
  if (!haveLmp()) GTEST_SKIP() << "lmp not found (Debian's lammps, installed by build.sh)";
  const fs::path dir = freshDir("steps");
  const studies::StudyConfig cfg = shortTinyRun();
  std::optional<studies::PourInfo> pour;
  const EngineState packing = pouredPacking(cfg, dir / "cache", &pour);
  studies::LammpsExportOptions eo;
  eo.preload = false;
  studies::exportLammps(cfg, {packing}, {pour}, dir.string(), eo);
  const studies::LammpsManifest m =
      studies::lammpsManifestFromJson(nlohmann::json::parse(studies::readFile((dir / "manifest.json").string())));
  ASSERT_EQ(m.runs.size(), 1u);
  const studies::LammpsRun& run = m.runs[0];
  EXPECT_EQ(run.moveSteps, 500);
  EXPECT_EQ(run.seriesSteps, 100);
  runLmp(dir, run.input, run.log);

  // silodem from the same state: springs cleared, forces of that state, the same program.
  const EngineState start = withoutSprings(packing);
  Simulation sim(studies::sceneFor(cfg));
  sim.loadState(start);
  sim.setWallProgram(WallProgram({{run.moveSteps * cfg.model.dt, run.speed}}));
  sim.refreshForces();
  // And the import: LAMMPS's dumps measured by import against silodem's own states measured by
  // the same code. The states agree to round-off, so every measured number must agree closely.
  const fs::path imported = dir / "imported";
  const nlohmann::json result = studies::importLammps(dir.string(), imported.string(), {"test", "test", "test"});
  const studies::StudyResult r = studies::studyResultFromJson(result);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.provenance.engine, "LAMMPS");
  EXPECT_EQ(r.provenance.ranks, 1);
  EXPECT_NE(r.provenance.engineVersion.find("LAMMPS"), std::string::npos);
  EXPECT_FALSE(r.runs[0].relaxedToThreshold);  // a threshold of 1e-12 is not reached in 300 steps
  std::map<int64_t, std::string> snapshotAt = {{0, "start"}, {run.moveSteps, "stop"}, {run.lastStep(), "relaxed"}};
  for (const auto& [label, step] : run.moving) snapshotAt[step] = label;
  std::vector<int64_t> steps;
  for (int64_t k = 0; k <= run.lastStep(); k += run.seriesSteps) steps.push_back(k);
  for (const auto& [step, label] : snapshotAt) steps.push_back(step);
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  int64_t done = 0, compared = 0, measured = 0;
  double worst = 0, slowest = 1e9, rrWorst = 0, pairWorst = 0;
  for (int64_t step : steps) {
    ASSERT_TRUE(sim.step(step - done));
    done = step;
    const ParticleArrays& p = sim.particles();
    if (step % run.seriesSteps == 0) {
      const studies::LammpsGrains g =
          studies::readLammpsGrains((dir / run.dumpDir / ("grains." + std::to_string(step) + ".dump")).string());
      ASSERT_EQ(g.particles.size(), p.size());
      double dx = 0, vMax = 0;
      for (size_t k = 0; k < g.particles.size(); ++k) {
        const size_t i = static_cast<size_t>(g.particles.id[k]);  // silodem ids are insertion indices here
        ASSERT_EQ(p.id[i], g.particles.id[k]);
        dx = std::max(dx, norm(p.pos[i] - g.particles.pos[k]));
        vMax = std::max(vMax, norm(p.vel[i]));
      }
      worst = std::max(worst, dx);
      slowest = std::min(slowest, vMax);
      EXPECT_LT(dx, 1e-11) << "step " << step;
      // Contact by contact: every pair LAMMPS lists (pair/local) against silodem's record of it,
      // the force on the grain of the smaller id, normal and tangential parts together.
      const studies::LammpsPairs lp =
          studies::readLammpsPairs((dir / run.dumpDir / ("pairs." + std::to_string(step) + ".dump")).string());
      std::map<std::pair<int64_t, int64_t>, Vec3> ourPairs;
      double fMax = 0;
      for (const ContactRecord& c : sim.contacts()) {
        if (c.j < 0) continue;
        const int64_t a = p.id[c.i], b = p.id[c.j];
        ourPairs[{std::min(a, b), std::max(a, b)}] = a < b ? c.force : -1.0 * c.force;
        fMax = std::max(fMax, norm(c.force));
      }
      ASSERT_EQ(lp.idI.size(), ourPairs.size()) << "step " << step << ": pair contacts listed";
      double dF = 0;
      for (size_t e = 0; e < lp.idI.size(); ++e) {
        const int64_t a = lp.idI[e], b = lp.idJ[e];
        const Vec3 theirs = lp.normalForce[e] + lp.tangentialForce[e];
        auto it = ourPairs.find({std::min(a, b), std::max(a, b)});
        ASSERT_NE(it, ourPairs.end()) << "step " << step << ": LAMMPS's pair " << a << "-" << b << " is not silodem's";
        dF = std::max(dF, norm(it->second - (a < b ? theirs : -1.0 * theirs)));
      }
      EXPECT_LT(dF, 1e-9 * fMax) << "step " << step << ": pair forces";
      pairWorst = std::max(pairWorst, dF / fMax);
      ++compared;
    }
    if (!snapshotAt.count(step)) continue;
    const std::string label = snapshotAt[step];
    const Observables o = sim.observe();
    studies::SnapshotState state{p, sim.contacts(), (o.kineticTranslational + o.kineticRotational) / o.mobileCount,
                                 o.maxOverlap};
    const studies::Snapshot ours = studies::measureSnapshot(std::move(state), sim.config(), label, 0, 0, cfg, {},
                                                            (dir / ("ours_" + label + ".csv")).string(), "x.csv");
    const studies::SnapshotResult* theirs = nullptr;
    for (const studies::SnapshotResult& sr : r.runs[0].snapshots)
      if (sr.label == label) theirs = &sr;
    ASSERT_NE(theirs, nullptr) << label;
    const studies::SnapshotResult& a = ours.measured;
    const studies::SnapshotResult& b = *theirs;
    auto near = [&](double x, double y, const char* what) {
      EXPECT_NEAR(x, y, 1e-7 * (std::fabs(x) + 1e-3)) << label << " " << what;
    };
    near(a.apparentMass, b.apparentMass, "apparent mass");
    near(a.baseLoad, b.baseLoad, "base load");
    near(a.saturationStress, b.saturationStress, "saturation stress");
    near(a.height, b.height, "height");
    near(a.packingFraction, b.packingFraction, "packing fraction");
    near(a.kineticEnergyPerParticle, b.kineticEnergyPerParticle, "kinetic energy");
    near(a.maxOverlap, b.maxOverlap, "largest overlap");
    // The wall contacts are read differently by the two codes. LAMMPS's wall fixes report the
    // forces of the step (the dashpot at half-step velocities, the spring just capped);
    // silodem's contacts() evaluates them at the end of the step (full-step velocities, the
    // stored spring), as LAMMPS's pair/local does for pairs. A wall contact sliding past a
    // moving wall then reads zeta a little below 1 in silodem, 1 in LAMMPS: the two top bins of
    // the wall histogram may trade counts, every other bin must agree, and sigma_rr, which the
    // side-wall contacts load, differs by up to 9e-4 of itself in a slab (bound 2e-3).
    {
      const std::vector<int64_t>& wa = a.zeta.wall;
      const std::vector<int64_t>& wb = b.zeta.wall;
      ASSERT_EQ(wa.size(), wb.size());
      const size_t top = wa.size() - 2;  // the bin below the Coulomb bin
      for (size_t k = 0; k < top; ++k) EXPECT_EQ(wa[k], wb[k]) << label << ": wall zeta bin " << k;
      EXPECT_EQ(wa[top] + wa[top + 1], wb[top] + wb[top + 1]) << label << ": wall zeta at and near the limit";
    }
    EXPECT_EQ(a.zeta.bulk, b.zeta.bulk) << label << ": zeta histogram of the bulk pairs";
    ASSERT_EQ(a.stress.sigmaZZ.size(), b.stress.sigmaZZ.size()) << label;
    for (size_t k = 0; k < a.stress.sigmaZZ.size(); ++k) {
      near(a.stress.sigmaZZ[k], b.stress.sigmaZZ[k], "sigma_zz");
      const double rr = std::fabs(a.stress.sigmaRR[k] - b.stress.sigmaRR[k]) / std::max(std::fabs(a.stress.sigmaRR[k]), 1e-9);
      rrWorst = std::max(rrWorst, rr);
      EXPECT_LT(rr, 2e-3) << label << " sigma_rr at z " << a.stress.z[k];
    }
    EXPECT_EQ(a.janssen.ok, b.janssen.ok) << label;
    if (a.janssen.ok && b.janssen.ok) near(a.janssen.kappa, b.janssen.kappa, "Janssen kappa");
    ++measured;
  }
  std::printf("%lld dumps of %lld steps compared: max |dx| = %.3g d, pair forces within %.2g of the largest; %lld "
              "snapshots measured alike (sigma_rr within %.2g of itself)\n", static_cast<long long>(compared),
              static_cast<long long>(run.lastStep()), worst, pairWorst, static_cast<long long>(measured), rrWorst);
  EXPECT_EQ(compared, run.lastStep() / run.seriesSteps + 1);
  EXPECT_EQ(measured, static_cast<int64_t>(snapshotAt.size()));
  EXPECT_GT(slowest, 1e-4) << "the grains must move, or the comparison shows nothing";
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}

namespace {

// silodem's counterpart of the deck's preload: the packing without its springs, settled again
// with the wall at rest, checked every `every` steps against the pour's threshold as LAMMPS's
// fix halt does; the wall program then starts at time 0. `nudge` moves one grain (d) to give
// another realisation of the same protocol.
EngineState preloaded(const studies::StudyConfig& cfg, const EngineState& packing, int64_t every, double nudge) {
  EngineState st = withoutSprings(packing);
  for (size_t i = 0; i < st.particles.size(); ++i)
    if (!st.particles.immobile[i]) {
      st.particles.pos[i].x += nudge;
      break;
    }
  Simulation sim(studies::sceneFor(cfg));
  sim.loadState(st);
  sim.refreshForces();
  const int64_t most = std::llround(cfg.packing.settle_max_time / cfg.model.dt);
  for (int64_t k = 0; k < most; k += every) {
    EXPECT_TRUE(sim.step(every));
    if (studies::kineticEnergyPerParticle(sim) <= cfg.packing.settle_threshold) break;
  }
  EngineState out = sim.saveState();
  out.time = 0;
  out.programStart = 0;
  return out;
}

}  // namespace

TEST(LammpsDeck, TheTinyUpwardSweepRunByLammpsAgreesWithSilodemWithinTheNoise) {
  // The study end to end: exported (with the preload), run by LAMMPS, imported, against silodem
  // running the same protocol from the same packing. After the preload the two runs are two
  // realisations of one chaotic process, not one trajectory, so they agree only as well as two
  // silodem runs from states 1e-9 d apart do: the bounds are from those (see below).
  if (!haveLmp()) GTEST_SKIP() << "lmp not found (Debian's lammps, installed by build.sh)";
  const fs::path dir = freshDir("study");
  const studies::StudyConfig cfg =
      studies::resolveConfig("upward-sweep", "tiny", "", {"packing.replicas=1"}).config;
  std::optional<studies::PourInfo> pour;
  const EngineState packing = pouredPacking(cfg, dir / "cache", &pour);
  studies::exportLammps(cfg, {packing}, {pour}, dir.string(), {});
  const studies::LammpsManifest m =
      studies::lammpsManifestFromJson(nlohmann::json::parse(studies::readFile((dir / "manifest.json").string())));
  ASSERT_EQ(m.runs.size(), 1u);
  runLmp(dir, m.runs[0].input, m.runs[0].log);
  const studies::StudyResult lmp =
      studies::studyResultFromJson(studies::importLammps(dir.string(), (dir / "imported").string(), {"t", "t", "t"}));
  ASSERT_EQ(lmp.runs.size(), 1u);

  auto snap = [](const studies::WallRunResult& r, const std::string& label) {
    for (const studies::SnapshotResult& s : r.snapshots)
      if (s.label == label) return s;
    ADD_FAILURE() << "no snapshot " << label;
    return studies::SnapshotResult{};
  };
  // The mean of a series over the move, past its first 0.1 d (the series, 10 samples, is far
  // less noisy than one snapshot of a moving pile).
  auto moveMean = [](const studies::WallRunResult& r, const std::vector<double>& v) {
    double sum = 0;
    int n = 0;
    for (size_t k = 0; k < v.size(); ++k)
      if (r.series.phase[k] == "move" && std::fabs(r.series.wallDistance[k]) > 0.1) sum += v[k], ++n;
    return n ? sum / n : NAN;
  };
  struct Quantity {
    const char* name;
    std::function<double(const studies::WallRunResult&)> of;
  };
  const std::vector<Quantity> quantities = {
      {"apparent mass over the move", [&](const studies::WallRunResult& r) { return moveMean(r, r.series.apparentMass); }},
      {"saturation stress over the move",
       [&](const studies::WallRunResult& r) { return moveMean(r, r.series.saturationStress); }},
      {"apparent mass at the stop", [&](const studies::WallRunResult& r) { return snap(r, "stop").apparentMass; }},
      {"apparent mass relaxed", [&](const studies::WallRunResult& r) { return snap(r, "relaxed").apparentMass; }},
      {"saturation stress relaxed", [&](const studies::WallRunResult& r) { return snap(r, "relaxed").saturationStress; }},
      {"Janssen kappa relaxed", [&](const studies::WallRunResult& r) { return snap(r, "relaxed").janssen.kappa; }},
  };
  // Four silodem realisations: the packing without springs, nudged by 0 to 3e-9 d, preloaded.
  const int K = 4;
  std::vector<studies::WallRunResult> ours;
  fs::create_directories(dir / "ours" / "snapshots");
  for (int k = 0; k < K; ++k) {
    const EngineState start = preloaded(cfg, packing, m.runs[0].seriesSteps, 1e-9 * k);
    ours.push_back(studies::runWall(cfg, start, cfg.sweep.speeds[0], (dir / "ours").string(), "run0", {}).run);
  }
  // Before the wall moves both codes have preloaded the same state for 10,000 steps: one
  // trajectory still, to round-off grown over those steps (measured: equal to 4 digits).
  for (const char* what : {"apparent mass", "saturation stress"}) {
    const bool mass = std::string(what) == "apparent mass";
    const double a = mass ? snap(ours[0], "start").apparentMass : snap(ours[0], "start").saturationStress;
    const double b = mass ? snap(lmp.runs[0], "start").apparentMass : snap(lmp.runs[0], "start").saturationStress;
    EXPECT_NEAR(b / a, 1.0, 0.01) << "start: " << what;
  }
  // After it they are realisations of one process. LAMMPS's value must lie within 4 standard
  // deviations of silodem's spread (times sqrt(1 + 1/K) for a new draw against a mean of K).
  // Measured: LAMMPS was 0.1 to 2.1 of their deviations away (1.0 to 1.3 with six realisations).
  for (const Quantity& q : quantities) {
    double mean = 0, var = 0;
    for (const auto& r : ours) mean += q.of(r) / K;
    for (const auto& r : ours) var += (q.of(r) - mean) * (q.of(r) - mean) / (K - 1);
    const double sd = std::sqrt(var), theirs = q.of(lmp.runs[0]);
    std::printf("%-32s silodem %.4f +- %.4f (sd of %d), LAMMPS %.4f: %.2f sd\n", q.name, mean, sd, K, theirs,
                std::fabs(theirs - mean) / sd);
    EXPECT_GT(sd, 0) << q.name << ": the realisations must differ";
    EXPECT_LE(std::fabs(theirs - mean), 4 * sd * std::sqrt(1.0 + 1.0 / K)) << q.name;
  }
  EXPECT_EQ(lmp.provenance.engine, "LAMMPS");
  EXPECT_EQ(lmp.provenance.pouredBy, "silodem");
  EXPECT_TRUE(lmp.runs[0].relaxedToThreshold);
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}

TEST(LammpsDeck, ThePlanIsTheStepsSilodemRunsAndSamples) {
  // The deck's steps (manifest) against a silodem run of the same config, with no LAMMPS: every
  // series sample and snapshot at the steps the plan dumps, and a relaxation that never reaches
  // its threshold ending after the plan's number of checks. The numbers are chosen so that the
  // clock matters: 100 steps of movement, checks every 30, relax_max_time 0.009 tau. The exact
  // product says 3 intervals; silodem's clock (t += dt) says 0.00899999... after 3, so 4.
  const studies::StudyConfig cfg =
      studies::resolveConfig("upward-sweep", "tiny", "",
                             {"sweep.move_distance=0.001", "sweep.snapshot_distances=[0.0005]",
                              "measure.series_interval=0.003", "sweep.relax_max_time=0.009",
                              "sweep.relax_threshold=1e-300", "packing.replicas=1"})
          .config;
  const studies::LammpsRun plan = studies::lammpsRunPlan(cfg, cfg.sweep.speeds[0], "run0", 0);
  ASSERT_EQ(plan.moveSteps, 100);
  ASSERT_EQ(plan.seriesSteps, 30);
  EXPECT_EQ(plan.relaxChecks, 4);
  const fs::path dir = freshDir("plan");
  fs::create_directories(dir / "snapshots");
  Simulation column = studies::baseAndColumn(studies::sceneFor(cfg), 60, 3);
  const studies::WallRunOutcome out =
      studies::runWall(cfg, column.saveState(), cfg.sweep.speeds[0], dir.string(), "run0", {});
  const double dt = cfg.model.dt;
  EXPECT_FALSE(out.run.relaxedToThreshold);
  EXPECT_EQ(std::llround(out.run.relaxTime / dt), plan.relaxChecks * plan.seriesSteps);
  std::vector<int64_t> ours, planned;
  for (double t : out.run.series.time) ours.push_back(std::llround(t / dt));
  for (int64_t k = 0; k <= plan.moveSteps; k += plan.seriesSteps) planned.push_back(k);
  for (int64_t m = 1; m <= plan.relaxChecks; ++m) planned.push_back(plan.moveSteps + m * plan.seriesSteps);
  EXPECT_EQ(ours, planned) << "series steps";
  std::vector<std::pair<std::string, int64_t>> snaps, plannedSnaps = {{"start", 0}};
  for (const studies::SnapshotResult& s : out.run.snapshots) snaps.push_back({s.label, std::llround(s.time / dt)});
  for (const auto& m : plan.moving) plannedSnaps.push_back(m);
  plannedSnaps.push_back({"stop", plan.moveSteps});
  plannedSnaps.push_back({"relaxed", plan.lastStep()});
  EXPECT_EQ(snaps, plannedSnaps) << "snapshot steps";
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}

TEST(LammpsDeck, TwoReplicasComeBackAsASilodemStudyOfTwoReplicas) {
  // Tags, files and statistics of a two-replica import are those of a silodem run of two
  // replicas: replica 1's run is "replica1-run0", its files "replica1-...", the summary's
  // numbers have two values each.
  if (!haveLmp()) GTEST_SKIP() << "lmp not found (Debian's lammps, installed by build.sh)";
  const fs::path dir = freshDir("replicas");
  studies::StudyConfig cfg = shortTinyRun();
  cfg.packing.replicas = 2;
  std::vector<EngineState> packings;
  std::vector<std::optional<studies::PourInfo>> pours;
  for (int k = 0; k < 2; ++k) {
    std::optional<studies::PourInfo> pour;
    packings.push_back(pouredPacking(studies::replicaConfig(cfg, k), dir / "cache", &pour));
    pours.push_back(pour);
  }
  studies::LammpsExportOptions eo;
  eo.preload = false;
  studies::exportLammps(cfg, packings, pours, dir.string(), eo);
  const studies::LammpsManifest m =
      studies::lammpsManifestFromJson(nlohmann::json::parse(studies::readFile((dir / "manifest.json").string())));
  ASSERT_EQ(m.runs.size(), 2u);
  EXPECT_EQ(m.runs[1].tag, "replica1-run0");
  EXPECT_EQ(m.runs[1].data, "packing1.data");
  for (const studies::LammpsRun& r : m.runs) runLmp(dir, r.input, r.log);
  const fs::path out = dir / "imported";
  const studies::StudyResult r =
      studies::studyResultFromJson(studies::importLammps(dir.string(), out.string(), {"t", "t", "t"}));
  EXPECT_EQ(r.replicas, 2);
  ASSERT_EQ(r.packings.size(), 2u);
  EXPECT_EQ(r.packings[1].seed, cfg.packing.seed + 1);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[1].tag, "replica1-run0");
  EXPECT_EQ(r.runReplica, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.initial.apparentMass.values.size(), 2u);
  EXPECT_NE(r.initial.apparentMass.values[0], r.initial.apparentMass.values[1]) << "two packings, two values";
  EXPECT_TRUE(fs::exists(out / "snapshots" / "replica1-packing.csv"));
  EXPECT_TRUE(fs::exists(out / "snapshots" / "replica1-run0_relaxed.csv"));
  EXPECT_EQ(r.packings[1].snapshot.particlesFile, "snapshots/replica1-packing.csv");
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}
