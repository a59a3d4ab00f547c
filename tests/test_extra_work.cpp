// Modelling only what a scene requires must be a pure saving: the work the engine skips
// (tangential springs and rotation without friction, pairs of two immobile base grains), done
// anyway through EngineAids::extraWork, leaves the trajectory bit-identical. The benchmark
// (`silodem bench --savings`) times the same switches.
#include <gtest/gtest.h>

#include <cstring>

#include "silodem/engine/simulation.h"
#include "silodem/studies/scenes.h"

using namespace silodem;

namespace {

Simulation frictionlessPour(const EngineAids::ExtraWork& extra) {
  SceneConfig c;
  c.cylinderRadius = 4;
  c.contact.mu = 0;
  c.contact.mu_wall = 0;
  EngineAids aids;
  aids.extraWork = extra;
  Simulation sim = studies::baseAndColumn(c, 300, 11, 3.0, 1.1, aids);
  sim.setWallProgram(WallProgram({{0.5, 0.0}, {1.0, 0.05}}));
  return sim;
}

bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(ExtraWork, SkippedWorkDoneAnywayChangesNothing) {
  Simulation lean = frictionlessPour({});
  ASSERT_TRUE(lean.step(12000));
  EngineAids::ExtraWork rotation, tangential, pairs;
  rotation.rotation = true;
  tangential.tangential = true;
  pairs.immobilePairs = true;
  for (const auto& [name, extra] : {std::pair{"rotation", rotation}, std::pair{"tangential", tangential},
                                    std::pair{"immobile pairs", pairs}}) {
    Simulation full = frictionlessPour(extra);
    ASSERT_TRUE(full.step(12000)) << name;
    EXPECT_TRUE(sameBits(lean.particles().pos, full.particles().pos)) << name;
    EXPECT_TRUE(sameBits(lean.particles().vel, full.particles().vel)) << name;
    // Without friction no torque arises: integrated or not, no grain turns.
    for (const Vec3& w : full.particles().omega) ASSERT_EQ(norm2(w), 0.0) << name;
  }
}

TEST(ExtraWork, ImmobilePairsAreOnlyListedWhenAskedFor) {
  EngineAids::ExtraWork pairs;
  pairs.immobilePairs = true;
  Simulation lean = frictionlessPour({}), full = frictionlessPour(pairs);
  ASSERT_TRUE(lean.step(1));
  ASSERT_TRUE(full.step(1));
  // The rough base touches itself: listing its pairs is work the lean list never does.
  EXPECT_GT(full.neighborEntries(), lean.neighborEntries());
}

// Alike grains use constants for radius and mass; reading them per grain gives the same bits.
TEST(ExtraWork, ConstantsForAlikeGrainsChangeNothing) {
  auto pour = [](bool perGrain) {
    SceneConfig c;
    c.cylinderRadius = 4;
    EngineAids aids;
    aids.extraWork.perGrainProperties = perGrain;
    Simulation sim = studies::baseAndColumn(c, 300, 7, 3.0, 1.1, aids);
    EXPECT_TRUE(sim.step(12000));
    return sim;
  };
  const Simulation lean = pour(false), full = pour(true);
  EXPECT_TRUE(sameBits(lean.particles().pos, full.particles().pos));
  EXPECT_TRUE(sameBits(lean.particles().vel, full.particles().vel));
  EXPECT_TRUE(sameBits(lean.particles().omega, full.particles().omega));
  EXPECT_GT(lean.observe().kineticRotational, 0);  // friction and rotation in play
}
