// Determinism: the force summation order is fixed by the neighbour list, not by the thread
// partition, so any thread count gives bit-identical trajectories.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <random>

#include "silodem/engine/simulation.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/state_file.h"

using namespace silodem;

namespace {

Simulation pour(int threads, double zBottom = 3.0) {
  SceneConfig c;
  c.cylinderRadius = 4;
  c.threads = threads;
  Simulation sim = studies::baseAndColumn(c, 400, 5, zBottom);
  sim.setWallProgram(WallProgram({{0.5, 0.0}, {1.0, 0.05}}));
  return sim;
}

bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

// Each thread's stage times (the bench's per-thread lines): the first thread never waits for
// an earlier one, both do their own pair forces and count their own steps, and the laps of
// thread 0 and the serial stages fit in the wall time of the steps (a wait counted twice would
// not). One thread has no waits at all. A team that grows keeps what was timed before.
TEST(Threads, EachThreadTimesItsOwnStagesAndWaits) {
  Simulation two = pour(2);
  two.setAdaptiveThreads(false);
  two.setStageTiming(true);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(two.step(2000));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<StageTimings> perThread = two.threadStageTimings();
  ASSERT_EQ(perThread.size(), 2u);
  EXPECT_EQ(perThread[0].flagWait, 0.0);
  for (const StageTimings& t : perThread) {
    EXPECT_EQ(t.steps, 2000);
    EXPECT_GT(t.pairForces, 0);
    EXPECT_GT(t.kick, 0);
  }
  const StageTimings st = two.stageTimings();
  EXPECT_EQ(st.pairForces, perThread[0].pairForces);
  const double laps = st.drift + st.rebuild + st.nearBuild + st.pairForces + st.walls + st.kick + st.checks +
                      st.barrierWait + st.flagWait;
  EXPECT_LE(laps, wall);
  EXPECT_GT(laps, 0.5 * wall);

  Simulation one = pour(1);
  one.setStageTiming(true);
  ASSERT_TRUE(one.step(1000));
  const std::vector<StageTimings> alone = one.threadStageTimings();
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_GT(alone[0].pairForces, 0);
  EXPECT_EQ(alone[0].barrierWait, 0.0);
  EXPECT_EQ(alone[0].flagWait, 0.0);
  const double before = alone[0].pairForces;
  one.setThreads(2);
  one.setAdaptiveThreads(false);
  ASSERT_TRUE(one.step(1000));
  const std::vector<StageTimings> grown = one.threadStageTimings();
  ASSERT_EQ(grown.size(), 2u);
  EXPECT_GT(grown[0].pairForces, before);
  EXPECT_EQ(grown[0].steps, 2000);
  EXPECT_EQ(grown[1].steps, 1000);
}

TEST(Threads, OneAndTwoThreadsAreBitIdentical) {
  Simulation one = pour(1), two = pour(2);
  ASSERT_TRUE(one.step(15000));
  ASSERT_TRUE(two.step(15000));
  EXPECT_TRUE(sameBits(one.particles().pos, two.particles().pos));
  EXPECT_TRUE(sameBits(one.particles().vel, two.particles().vel));
  EXPECT_TRUE(sameBits(one.particles().omega, two.particles().omega));
  EXPECT_GT(one.observe().kineticTranslational, 0);
}

TEST(Threads, SwitchingThreadCountMidRunChangesNothing) {
  Simulation a = pour(1), b = pour(2);
  ASSERT_TRUE(a.step(5000));
  ASSERT_TRUE(b.step(2000));
  b.setThreads(1);
  ASSERT_TRUE(b.step(3000));
  EXPECT_TRUE(sameBits(a.particles().pos, b.particles().pos));
}

namespace {

// The checksum of state files over the bits of the trajectory's end state.
uint64_t stateHash(const Simulation& sim) {
  std::string bytes;
  for (const std::vector<Vec3>* v : {&sim.particles().pos, &sim.particles().vel, &sim.particles().omega})
    bytes.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(Vec3));
  return studies::stateChecksum(bytes.data(), bytes.size());
}

}  // namespace

// The force blocks are the same for every thread count, so one to four threads (more threads
// than this machine has cores included) sum every force in the same order.
TEST(Threads, OneToFourThreadsAreBitIdentical) {
  std::vector<Simulation> runs;
  for (int t = 1; t <= 4; ++t) {
    runs.push_back(pour(t));
    runs.back().setAdaptiveThreads(false);  // really on t threads
    ASSERT_TRUE(runs.back().step(8000));
  }
  for (int t = 2; t <= 4; ++t) {
    SCOPED_TRACE(t);
    EXPECT_TRUE(sameBits(runs[0].particles().pos, runs[t - 1].particles().pos));
    EXPECT_TRUE(sameBits(runs[0].particles().vel, runs[t - 1].particles().vel));
  }
}

// The forces too, on a column that lands on the base within the run: the base grains' forces
// are gathered at a region's last step only, from cross slots the first thread's block writes.
TEST(Threads, OneToFourThreadsGiveTheSameForcesAndBaseLoad) {
  std::vector<Simulation> runs;
  for (int t = 1; t <= 4; ++t) {
    runs.push_back(pour(t, 2.55));  // 0.05 d above the highest base grain
    runs.back().setAdaptiveThreads(false);
    ASSERT_TRUE(runs.back().step(15000));
  }
  const double load = runs[0].observe().baseLoad;
  EXPECT_GT(load, 10);  // the column has landed on the base (grains of mass about 1)
  for (int t = 2; t <= 4; ++t) {
    SCOPED_TRACE(t);
    EXPECT_TRUE(sameBits(runs[0].particles().force, runs[t - 1].particles().force));
    EXPECT_TRUE(sameBits(runs[0].particles().torque, runs[t - 1].particles().torque));
    EXPECT_EQ(load, runs[t - 1].observe().baseLoad);
  }
}

// A short pour (falling, colliding, list builds, a reordering) against the hash this code gave
// when it was written. A change in the engine that changes any bit of a trajectory shows here;
// if the change is meant, the new hash is recorded with the reason in the commit. Hashes hold
// for one instruction set (engineIsa()): other builds skip.
TEST(Threads, ShortTrajectoryMatchesTheStoredHash) {
  const std::string isa = engineIsa();
  const std::vector<std::pair<std::string, uint64_t>> stored = {
      {"avx512 fma", 0x697a00656ac3c07cull},  // -march=native on the 2-core AMD EPYC VM
  };
  Simulation sim = pour(2);
  ASSERT_TRUE(sim.step(6000));
  const uint64_t h = stateHash(sim);
  for (const auto& [which, hash] : stored)
    if (which == isa) {
      EXPECT_EQ(h, hash) << std::hex << "trajectory hash 0x" << h << " for " << isa;
      return;
    }
  GTEST_SKIP() << "no stored trajectory hash for an engine built with '" << isa << "' (this build gives 0x"
               << std::hex << h << ")";
}

// A longer pour, on to the side wall, with and without friction (none at all; none at the
// walls) and with either normal law, against the hashes the single-pass kernels of 8b86502
// gave: the lane passes must round every force as they did (without friction the normal
// force's product may fuse into the sums, with friction the Coulomb branch keeps it apart).
TEST(Threads, LongerTrajectoriesOfEachLawMatchTheStoredHashes) {
  struct Case {
    const char* name;
    double mu, muWall;
    uint64_t hash;  // for "avx512 fma", -march=native on the 2-core AMD EPYC VM
    NormalLaw law = NormalLaw::Hooke;
  };
  for (const Case& k : {Case{"frictionless", 0.0, 0.0, 0x1605bb9347638693ull},
                       Case{"frictionless walls", 0.5, 0.0, 0xf7a9a06611a44234ull},
                       Case{"frictional", 0.5, 0.5, 0x31a225212b6efe11ull},
                       Case{"Hertz, frictionless", 0.0, 0.0, 0xb692be15f1c70bd1ull, NormalLaw::Hertz},
                       Case{"Hertz, frictional", 0.5, 0.5, 0x16418403d9d8a7fdull, NormalLaw::Hertz}}) {
    SCOPED_TRACE(k.name);
    SceneConfig c;
    c.cylinderRadius = 4;
    c.threads = 2;
    c.contact.mu = k.mu;
    c.contact.mu_wall = k.muWall;
    c.contact.law = k.law;
    Simulation sim = studies::baseAndColumn(c, 400, 5);
    sim.setWallProgram(WallProgram({{0.5, 0.0}, {1.0, 0.05}}));
    ASSERT_TRUE(sim.step(30000));  // long enough for the grains to reach the side wall
    const uint64_t h = stateHash(sim);
    if (std::string(engineIsa()) != "avx512 fma") GTEST_SKIP() << "no stored hash for " << engineIsa();
    EXPECT_EQ(h, k.hash) << std::hex << "trajectory hash 0x" << h;
  }
}
