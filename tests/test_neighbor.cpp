// The Verlet list against brute force, and contact history across rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <utility>

#include "force_blocks.h"
#include "neighbor_list.h"
#include "silodem/engine/simulation.h"
#include "free_space.h"
#include "silodem/studies/scenes.h"

using namespace silodem;

namespace {

EngineParticles randomDense(int n, double box, uint64_t seed, double immobileFraction) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, box), ur(0.4, 0.6), uf(0, 1);
  EngineParticles p;
  for (int i = 0; i < n; ++i) {
    p.pos.push_back({u(rng), u(rng), u(rng)});
    p.radius.push_back(ur(rng));
    p.immobile.push_back(uf(rng) < immobileFraction ? 1 : 0);
  }
  return p;
}

}  // namespace

class NeighborComplete : public ::testing::TestWithParam<int> {};

TEST_P(NeighborComplete, EqualsBruteForce) {
  const int seed = GetParam();
  const int n = 1500;
  const EngineParticles p = randomDense(n, 10.0, seed, seed % 2 ? 0.2 : 0.0);
  const double skin = 0.1 + 0.1 * (seed % 3);
  for (int threads : {1, 2, 3, 4}) {
    NeighborList list;
    list.build(p.pos, p, skin, threads);
    std::set<std::pair<int, int>> found, expected;
    for (int i = 0; i < n; ++i)
      for (int e = list.offsets[i]; e < list.offsets[i + 1]; ++e)
        EXPECT_TRUE(found.insert({i, list.partner[e]}).second) << "duplicate pair";
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        if (p.immobile[i] && p.immobile[j]) continue;
        const double cut = p.radius[i] + p.radius[j] + skin;
        if (norm2(p.pos[i] - p.pos[j]) < cut * cut) expected.insert({i, j});
      }
    EXPECT_EQ(found, expected);
    EXPECT_GT(expected.size(), static_cast<size_t>(n));  // genuinely dense
    // The force blocks: every entry whose partner lies in a later block has one cross slot,
    // listed exactly once under its partner; every other entry stays inside its block.
    ForceBlocks fb;
    fb.build(list, n, true);
    std::multiset<int> slots(fb.revSlots.begin(), fb.revSlots.end());
    EXPECT_EQ(slots.size(), static_cast<size_t>(fb.crossSlot[n]));
    EXPECT_EQ(std::set<int>(slots.begin(), slots.end()).size(), slots.size());
    int block = 0;
    for (int i = 0; i < n; ++i) {
      while (i >= fb.blockStart[block + 1]) ++block;
      for (int e = list.offsets[i]; e < list.offsets[i + 1]; ++e) {
        const int j = list.partner[e];
        EXPECT_EQ(e >= fb.crossBegin[i], j >= fb.blockStart[block + 1]);
        if (e < fb.crossBegin[i]) continue;
        const int slot = fb.crossSlot[i] + (e - fb.crossBegin[i]);
        bool listed = false;
        for (int q = fb.revOffsets[j]; q < fb.revOffsets[j + 1]; ++q) listed |= fb.revSlots[q] == slot;
        EXPECT_TRUE(listed);
      }
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Seeds, NeighborComplete, ::testing::Values(1, 2, 3, 4));

// Renumbering a list gives what a build from the same positions in the new numbering gives:
// the same rows, partners and springs, bit for bit (a spring whose owner changes flips sign,
// a zero spring is +0 as in a fresh entry), for a random numbering of a dense random packing.
TEST(NeighborList, RenumberedEqualsABuildInTheNewNumbering) {
  const int n = 1200;
  const EngineParticles p = randomDense(n, 9.0, 5, 0.1);
  const double skin = 0.2;
  NeighborList list;
  list.build(p.pos, p, skin, 1);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  for (size_t e = 0; e < list.shear.size(); ++e)
    list.shear[e] = e % 3 == 0 ? Vec3{} : Vec3{u(rng), u(rng), e % 5 == 0 ? -0.0 : u(rng)};
  std::vector<int32_t> perm(n), newIndex(n);
  for (int k = 0; k < n; ++k) perm[k] = k;
  std::shuffle(perm.begin(), perm.end(), rng);
  for (int k = 0; k < n; ++k) newIndex[perm[k]] = k;
  EngineParticles q;
  for (int k = 0; k < n; ++k) {
    q.pos.push_back(p.pos[perm[k]]);
    q.radius.push_back(p.radius[perm[k]]);
    q.immobile.push_back(p.immobile[perm[k]]);
  }
  SpringSeeds seeds;
  list.seedsRenumbered(&newIndex, n, seeds);
  NeighborList built;
  built.build(q.pos, q, skin, 1, &seeds);
  NeighborList renumbered = list;
  renumbered.renumber(newIndex);
  EXPECT_EQ(renumbered.offsets, built.offsets);
  EXPECT_EQ(renumbered.partner, built.partner);
  ASSERT_EQ(renumbered.shear.size(), built.shear.size());
  EXPECT_EQ(std::memcmp(renumbered.shear.data(), built.shear.data(), built.shear.size() * sizeof(Vec3)), 0);
  EXPECT_GT(built.entries(), static_cast<size_t>(n));
}

// A build lists each thread's rows in a buffer of its own (the first thread's in the list):
// on any number of threads, fewer grains than threads included, and with one list reused
// across builds whose size grows and shrinks, it gives the rows, partners and carried springs
// of a fresh build on one thread, bit for bit.
TEST(NeighborList, AnyThreadCountAndAReusedListGiveAFreshBuildsBits) {
  const double skin = 0.2;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int threads : {1, 2, 3, 4}) {
    NeighborList reused;
    for (int n : {2, 1500, 300, 3, 2000, 1}) {
      const EngineParticles p = randomDense(n, 10.0 * std::cbrt(n / 1500.0) + 1, 20 + n, 0.1);
      // Springs to carry: those of a fresh build at a slightly smaller skin, some zero, some -0.
      NeighborList before;
      before.build(p.pos, p, 0.5 * skin, 1);
      for (size_t e = 0; e < before.shear.size(); ++e)
        before.shear[e] = e % 3 == 0 ? Vec3{} : Vec3{u(rng), e % 4 == 0 ? -0.0 : u(rng), u(rng)};
      SpringSeeds seeds;
      before.seedsRenumbered(nullptr, n, seeds);
      NeighborList fresh;
      fresh.build(p.pos, p, skin, 1, &seeds);
      reused.build(p.pos, p, skin, threads, &seeds);
      SCOPED_TRACE(::testing::Message() << threads << " threads, " << n << " grains");
      EXPECT_EQ(reused.offsets, fresh.offsets);
      EXPECT_EQ(reused.partner, fresh.partner);
      ASSERT_EQ(reused.shear.size(), fresh.shear.size());
      EXPECT_EQ(std::memcmp(reused.shear.data(), fresh.shear.data(), fresh.shear.size() * sizeof(Vec3)), 0);
      if (n >= 300) EXPECT_GT(fresh.entries(), static_cast<size_t>(n));  // dense, springs carried
      // The buffers keep room for a sixteenth more than the list, not what doubling left.
      EXPECT_LE(reused.partner.capacity(), fresh.entries() + fresh.entries() / 8 + 16);
    }
  }
}

TEST(NeighborList, SpreadOutConfigurationStaysBounded) {
  EngineParticles p = randomDense(50, 10.0, 9, 0);
  p.pos[3] = {1e7, -1e7, 1e8};  // a runaway particle must not make the grid explode
  NeighborList list;
  list.build(p.pos, p, 0.3, 1);
  EXPECT_EQ(list.offsets.size(), 51u);
}

namespace {

Simulation frictionalColumn(bool rebuildEveryStep, int threads) {
  SceneConfig c;
  c.cylinderRadius = 3;
  c.threads = threads;
  EngineAids aids;
  aids.rebuildEveryStep = rebuildEveryStep;
  return studies::baseAndColumn(c, 150, 11, 3.0, 1.1, aids);
}

}  // namespace

TEST(NeighborList, HistorySurvivesRebuilds) {
  Simulation a = frictionalColumn(false, 1);
  Simulation b = frictionalColumn(true, 1);
  ASSERT_TRUE(a.step(50000));
  ASSERT_TRUE(b.step(50000));
  EXPECT_GT(a.rebuildCount(), 5);
  EXPECT_LT(a.rebuildCount(), 50000 / 5);
  EXPECT_GE(b.rebuildCount(), 50000);
  // Pairs that enter or leave the list without touching contribute exact zeros, so the two
  // runs agree to round-off; a dropped spring would show as an O(1) difference.
  double worst = 0;
  for (size_t i = 0; i < a.particles().size(); ++i)
    worst = std::max(worst, norm(a.particles().pos[i] - b.particles().pos[i]));
  EXPECT_LT(worst, 1e-12);
  int sticking = 0;
  for (const ContactRecord& r : a.contacts())
    if (r.kind == ContactKind::Pair && r.ft > 1e-3 * r.fn) ++sticking;
  EXPECT_GT(sticking, 50);  // the scene really exercises tangential springs
}

// A state saved under one skin and continued under a smaller one (the tradeoff's skin sweep):
// the saved list may hold a touching pair that a list of the smaller skin, built from the same
// saved positions, would not, so the list is rebuilt from the positions now and every spring
// of a touching pair is kept.
TEST(NeighborList, StateSavedUnderOneSkinContinuesUnderAnother) {
  SceneConfig c = silodem::testing::freeSpace();
  c.skin = 1.0;
  // Listed at a gap of 0.8 d; each grain moves ~0.41 d (under half the skin) before they touch,
  // obliquely, so the contact has a tangential spring, and no rebuild happens in between.
  Simulation wide(c);
  wide.addParticle({-0.9, 0, 0}, 0.5, 1, false, {0.5, 0.1, 0});
  wide.addParticle({0.9, 0, 0}, 0.5, 1, false, {-0.5, -0.1, 0});
  ASSERT_TRUE(wide.step(1));
  const int64_t builds = wide.rebuildCount();
  ASSERT_TRUE(wide.step(8149));  // they touch at t = 0.813 tau (offset 0.16 d sideways by then)
  ASSERT_EQ(wide.rebuildCount(), builds);
  const EngineState st = wide.saveState();
  ASSERT_EQ(st.pairSprings.size(), 1u);
  ASSERT_GT(norm(st.pairSprings[0].s), 0);
  SceneConfig narrowCfg = c;
  narrowCfg.skin = 0.05;
  Simulation narrow(narrowCfg);
  ASSERT_NO_THROW(narrow.loadState(st));
  // The same spring (tangential elastic energy) and contact.
  EXPECT_DOUBLE_EQ(narrow.elasticEnergy(), wide.elasticEnergy());
  ASSERT_EQ(narrow.contacts().size(), 1u);
  // And the bounce ends alike: the same pair force on the same two grains.
  ASSERT_TRUE(wide.step(500));
  ASSERT_TRUE(narrow.step(500));
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(narrow.particles().vel[i].x, wide.particles().vel[i].x);
    EXPECT_DOUBLE_EQ(narrow.particles().vel[i].y, wide.particles().vel[i].y);
    EXPECT_DOUBLE_EQ(narrow.particles().omega[i].z, wide.particles().omega[i].z);
  }
}
