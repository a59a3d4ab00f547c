// Determinism: the force summation order is fixed by the neighbour list, not by the thread
// partition, so any thread count gives bit-identical trajectories.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "silodem/engine/simulation.h"
#include "silodem/studies/scenes.h"

using namespace silodem;

namespace {

Simulation pour(int threads) {
  SceneConfig c;
  c.cylinderRadius = 4;
  c.threads = threads;
  Simulation sim = studies::baseAndColumn(c, 400, 5);
  sim.setWallProgram(WallProgram({{0.5, 0.0}, {1.0, 0.05}}));
  return sim;
}

bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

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
