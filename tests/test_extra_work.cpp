// Modelling only what a scene requires must be a pure saving: the work the engine skips
// (tangential springs and rotation without friction, pairs of two immobile base grains), done
// anyway through EngineAids::extraWork, leaves the trajectory bit-identical. The benchmark
// (`silodem bench --savings`) times the same switches.
#include <gtest/gtest.h>

#include <algorithm>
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

namespace {

// A frictional column of 300 alike grains poured for 12,000 steps (stage timings on).
Simulation frictionalPour(const EngineAids& aids, uint64_t seed) {
  SceneConfig c;
  c.cylinderRadius = 4;
  Simulation sim = studies::baseAndColumn(c, 300, seed, 3.0, 1.1, aids);
  sim.setStageTiming(true);
  EXPECT_TRUE(sim.step(12000));
  return sim;
}

Simulation frictionalPour(const EngineAids::ExtraWork& extra, uint64_t seed) {
  EngineAids aids;
  aids.extraWork = extra;
  return frictionalPour(aids, seed);
}

void expectSameTrajectory(const Simulation& lean, const Simulation& full) {
  EXPECT_TRUE(sameBits(lean.particles().pos, full.particles().pos));
  EXPECT_TRUE(sameBits(lean.particles().vel, full.particles().vel));
  EXPECT_TRUE(sameBits(lean.particles().omega, full.particles().omega));
  EXPECT_GT(lean.observe().kineticRotational, 0);  // friction and rotation in play
}

}  // namespace

// Alike grains use constants for radius and mass; reading them per grain gives the same bits.
TEST(ExtraWork, ConstantsForAlikeGrainsChangeNothing) {
  EngineAids::ExtraWork perGrain;
  perGrain.perGrainProperties = true;
  expectSameTrajectory(frictionalPour(EngineAids::ExtraWork{}, 7), frictionalPour(perGrain, 7));
}

// Each step tests only the listed pairs within the second skin (near_list.h); testing every
// listed pair gives the same bits. A falling column: grains close in on each other fast, the
// near entries are rebuilt many times between list builds, and friction keeps springs.
TEST(ExtraWork, TestingOnlyNearPairsChangesNothing) {
  EngineAids::ExtraWork farPairs;
  farPairs.farPairs = true;
  const Simulation lean = frictionalPour(EngineAids::ExtraWork{}, 5);
  expectSameTrajectory(lean, frictionalPour(farPairs, 5));
  // Between the list builds (and the renumberings every 1,000 steps) the near entries were
  // rebuilt on their own: the second skin was in play.
  const StageTimings t = lean.stageTimings();
  EXPECT_GT(t.nearBuilds, t.rebuilds + 12000 / 1000 + 10);
}

// The width of the second skin changes no result either (engine/src/near_skin.h): the width
// the engine chooses at each near build, the widest and the narrowest, held fixed, give the same
// bits. The falling column is fast at first and then settles: the chosen width moves.
TEST(ExtraWork, TheSecondSkinsWidthChangesNothing) {
  const Simulation chosen = frictionalPour(EngineAids{}, 5);
  int64_t builds[2] = {};
  int k = 0;
  for (double width : {kNearSkin, kNearSkin / 16}) {
    EngineAids aids;
    aids.nearSkin = width;
    SCOPED_TRACE(width);
    const Simulation fixed = frictionalPour(aids, 5);
    expectSameTrajectory(chosen, fixed);
    EXPECT_EQ(fixed.stageTimings().nearSkin, width);
    builds[k++] = fixed.stageTimings().nearBuilds;
  }
  // The narrowest skin builds more often; the chosen width ends below the widest (the column
  // has settled) with builds between the two fixed widths' counts.
  const StageTimings t = chosen.stageTimings();
  EXPECT_LT(builds[0], builds[1]);
  EXPECT_LT(t.nearSkin, kNearSkin);
  EXPECT_GE(t.nearSkin, kNearSkin / 16);
  EXPECT_LT(t.nearBuilds, builds[1]);
}

// The pair and side-wall kernels take their entries in chunks, the contact law in vector lanes
// with a scalar remainder (pair_kernel.h). Chunks of one entry (no lanes at all) and of seven
// (chunk ends inside a grain's entries, short remainders) give the bits of the full chunks: an
// entry's forces do not depend on where it falls.
TEST(ExtraWork, LaneChunksChangeNothing) {
  const Simulation full = frictionalPour(EngineAids{}, 9);
  for (int chunk : {1, 7}) {
    EngineAids aids;
    aids.laneChunk = chunk;
    SCOPED_TRACE(chunk);
    expectSameTrajectory(full, frictionalPour(aids, 9));
  }
}

// Hot grains (engine/src/hot_grains.h) change no result: a pile of 1,000 grains near rest,
// into which a fast grain is shot from above, gives the same bits without them. With them the
// near entries are built less often: the shot grain no longer decides alone when.
TEST(ExtraWork, HotGrainsChangeNothing) {
  SceneConfig c;
  c.cylinderRadius = 4;
  EngineState pile;
  {
    Simulation sim = studies::baseAndColumn(c, 1000, 3, 3.0, 1.1);
    ASSERT_TRUE(sim.step(100000));
    pile = sim.saveState();
  }
  auto run = [&](bool noHot, int threads) {
    EngineAids aids;
    aids.noHotGrains = noHot;
    SceneConfig ct = c;
    ct.threads = threads;
    Simulation sim(ct, aids);
    sim.setAdaptiveThreads(false);
    sim.loadState(pile);
    // Two diameters above the pile's top, at 3 d/tau: it lands within 6,000 steps.
    double top = 0;
    for (const Vec3& r : sim.particles().pos) top = std::max(top, r.z);
    sim.addParticle({0.5, -0.5, top + 2}, 0.5, 1.0, false, {0.3, 0.2, -3});
    sim.setStageTiming(true);
    EXPECT_TRUE(sim.step(10000));
    return sim;
  };
  const Simulation cold = run(true, 1);
  EXPECT_EQ(cold.stageTimings().hotGrains, 0);
  // On one to four threads: the blocks' hot grains are chosen by the threads that own them.
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    const Simulation hot = run(false, threads);
    // The shot grain (the last added) hit the pile: in free fall it would now go at 4 d/tau.
    EXPECT_LT(norm2(hot.particles().vel.back()), 2.0 * 2.0);
    expectSameTrajectory(hot, cold);
    EXPECT_GT(hot.stageTimings().hotGrains, 0);
    EXPECT_LT(hot.stageTimings().nearBuilds, cold.stageTimings().nearBuilds);
  }
}

// A hot grain's moves are checked against the list's skin at every step, since the near
// builds no longer wait for it: one layer of grains at rest on the floor, onto which a grain
// is shot from above. The layer asks for no build; the shot grain, hot after its first near
// builds, must still get the list rebuilt before it reaches the layer, or it would fall
// through it. It bounces, with the bits of the run without hot grains.
TEST(ExtraWork, AHotGrainsMovesAreCheckedAgainstTheList) {
  auto run = [](bool noHot, int threads) {
    SceneConfig c;
    c.cylinderRadius = 6;
    c.threads = threads;
    EngineAids aids;
    aids.noHotGrains = noHot;
    Simulation sim(c, aids);
    sim.setAdaptiveThreads(false);
    for (int x = -5; x <= 5; ++x)
      for (int y = -5; y <= 5; ++y)
        if (x * x + y * y <= 25) sim.addParticle({1.0 * x, 1.0 * y, 0.5}, 0.5, 1.0);
    EXPECT_TRUE(sim.step(3000));
    sim.addParticle({0.1, 0.05, 5}, 0.5, 1.0, false, {0, 0, -10});
    sim.setStageTiming(true);
    double highest = 0;
    for (int k = 0; k < 20; ++k) {
      EXPECT_TRUE(sim.step(500));
      const Vec3 r = sim.particles().pos.back();
      if (k >= 10) highest = std::max(highest, r.z);
    }
    EXPECT_GT(highest, 1.4);  // on or above the layer, not through it
    return sim;
  };
  const Simulation cold = run(true, 1);
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    const Simulation hot = run(false, threads);
    expectSameTrajectory(hot, cold);
    EXPECT_GT(hot.stageTimings().hotGrains, 0);
    // The layer at rest left the builds to the shot grain, and hot it asked for fewer.
    EXPECT_LT(hot.stageTimings().nearBuilds, cold.stageTimings().nearBuilds);
  }
}

// A renumbering due when the grains are already in spatial order keeps the list, the blocks and
// the near entries (simulation.cpp); renumbering anyway gives the same bits. A column poured
// and left to settle: late in the run the renumberings find the grains in order.
TEST(ExtraWork, KeepingAnOrderAlreadySpatialChangesNothing) {
  auto settled = [](bool renumberAnyway) {
    SceneConfig c;
    c.cylinderRadius = 4;
    EngineAids aids;
    aids.renumberInOrder = renumberAnyway;
    Simulation sim = studies::baseAndColumn(c, 300, 5, 3.0, 1.1, aids);
    EXPECT_TRUE(sim.step(80000));  // in order from about step 65,000 on
    return sim;
  };
  const Simulation kept = settled(false), renumbered = settled(true);
  expectSameTrajectory(kept, renumbered);
  const StageTimings t = kept.stageTimings();
  EXPECT_GT(t.renumberingsInOrder, 0);
  EXPECT_GT(t.renumberings, 0);  // the first, and while the column falls
  EXPECT_EQ(renumbered.stageTimings().renumberingsInOrder, 0);
  EXPECT_EQ(t.renumberings + t.renumberingsInOrder, renumbered.stageTimings().renumberings);
}
