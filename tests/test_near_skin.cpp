// The width of the second skin (engine/src/near_skin.h), chosen from made-up counts and moves.
// That the width changes no result is tested on trajectories in test_extra_work.cpp.
#include <gtest/gtest.h>

#include "near_skin.h"

using silodem::NearSkinChooser;

namespace {

constexpr double kWidest = 0.02, kNarrowest = kWidest / NearSkinChooser::kNarrowing;

// Counts of a pile: 2 touching pairs a grain and 4.5 listed, with untouching pairs spread
// evenly over the gaps below 0.3 d, so that each skin holds gap / 0.3 of the 2.5 others.
NearSkinChooser::Counts pileCounts(double skin, int64_t grains) {
  auto within = [&](double gap) { return static_cast<int64_t>(grains * (2.0 + 2.5 * gap / 0.3)); };
  return {within(0.5 * skin), within(skin), within(2 * skin), static_cast<int64_t>(grains * 4.5)};
}

// Builds `n` times: each time the fastest grain has gone half the skin, at `perStep` d a step.
double settle(NearSkinChooser& c, double perStep, int n) {
  for (int k = 0; k < n; ++k) {
    const double skin = c.skin();
    const int64_t steps = std::max<int64_t>(1, static_cast<int64_t>(0.5 * skin / perStep));
    const double move = perStep * static_cast<double>(steps);
    c.choose(pileCounts(skin, 1000), move * move, steps);
  }
  return c.skin();
}

}  // namespace

TEST(NearSkin, StartsAtTheWidest) {
  NearSkinChooser c;
  c.reset(kNarrowest, kWidest);
  EXPECT_EQ(c.skin(), kWidest);
}

// Grains hardly moving: builds are rare at any width, so the narrowest walks the fewest pairs.
TEST(NearSkin, APileAtRestGoesToTheNarrowest) {
  NearSkinChooser c;
  c.reset(kNarrowest, kWidest);
  EXPECT_EQ(settle(c, 1e-9, 20), kNarrowest);
  EXPECT_EQ(settle(c, 1e-9, 5), kNarrowest);  // and stays there, never below
}

// Grains falling at 5 d/tau with dt = 1e-4 tau (5e-4 d a step): at the narrowest a build would
// come every step or two, costing far more than the pairs it leaves out.
TEST(NearSkin, FastGrainsKeepTheWidest) {
  NearSkinChooser c;
  c.reset(kNarrowest, kWidest);
  EXPECT_EQ(settle(c, 5e-4, 20), kWidest);
  // From the narrowest it widens back, one doubling a build, and never past the widest.
  NearSkinChooser n;
  n.reset(kNarrowest, kWidest);
  settle(n, 1e-9, 20);
  ASSERT_EQ(n.skin(), kNarrowest);
  EXPECT_EQ(settle(n, 5e-4, 3), kNarrowest * 8);
  EXPECT_EQ(settle(n, 5e-4, 20), kWidest);
}

// In between, the width where the pairs saved balance the builds added. With these counts a
// skin s walks 1000 (2 + 2.5 s / 0.3) entries a step and builds cost 0.7 * 4500 * 2 v / s, so the
// best skin is sqrt(0.7 * 4500 * 2 v * 0.3 / 2500): for v = 1e-5 d a step, 0.00275 d.
TEST(NearSkin, ModerateMovesSettleNearTheBalance) {
  NearSkinChooser c;
  c.reset(kNarrowest, kWidest);
  const double s = settle(c, 1e-5, 20);
  EXPECT_TRUE(s == kWidest / 8 || s == kWidest / 4) << s;  // 0.0025 or 0.005 around 0.00275
}

// Nothing known, nothing changed: no counts yet, no step since the build, or no move measured.
TEST(NearSkin, KeepsTheWidthWithoutData) {
  NearSkinChooser c;
  c.reset(kNarrowest, kWidest);
  EXPECT_EQ(c.choose(NearSkinChooser::Counts{}, 0.0, 100), kWidest);
  EXPECT_EQ(c.choose(pileCounts(kWidest, 1000), 0.0, 0), kWidest);
  EXPECT_EQ(c.choose(pileCounts(kWidest, 1000), -1.0, 100), kWidest);
}

// A fixed width (bounds equal) never moves.
TEST(NearSkin, EqualBoundsFixTheWidth) {
  NearSkinChooser c;
  c.reset(0.3, 0.3);
  EXPECT_EQ(settle(c, 1e-9, 5), 0.3);
  EXPECT_EQ(settle(c, 5e-4, 5), 0.3);
}
