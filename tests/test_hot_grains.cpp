// The choice of hot grains (engine/src/hot_grains.h) from made-up moves. That hot grains
// change no result is tested on a trajectory in test_extra_work.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "hot_grains.h"

using silodem::HotGrains;
using silodem::Vec3;

namespace {

constexpr int kBlock = 4 * HotGrains::kMaxShareDivisor;  // a block allowed four hot grains
constexpr double kAllowed = 0.01;                         // the allowed move, d
constexpr double kAllowed2 = kAllowed * kAllowed;

// A block of grains that moved `share` of the allowed move each, along x, since `builtAt`
// (all at the origin, so that equal shares are equal moves to the bit).
struct Block {
  std::vector<Vec3> pos, builtAt;
  explicit Block(double share) : pos(kBlock), builtAt(kBlock) {
    for (int i = 0; i < kBlock; ++i) pos[i] = builtAt[i] + Vec3{share * kAllowed, 0, 0};
  }
  void move(int i, double share) { pos[i] = builtAt[i] + Vec3{share * kAllowed, 0, 0}; }
};

}  // namespace

TEST(HotGrains, OnlyGrainsPastTheShareAreHot) {
  Block b(0.9 * HotGrains::kShare);
  b.move(7, 1.1 * HotGrains::kShare);
  b.move(100, 0.99);
  HotGrains hot;
  hot.reset(kBlock, 1);
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, true);
  ASSERT_EQ(hot.count[0], 2);
  EXPECT_EQ(hot.list[0], 7);
  EXPECT_EQ(hot.list[1], 100);
  for (int i = 0; i < kBlock; ++i) EXPECT_EQ(hot.flag[i], i == 7 || i == 100) << i;
}

TEST(HotGrains, PastTheCapTheFastestAreHot) {
  Block b(0.1);
  // Six candidates for the block's four places; grains 10 and 20 tie for the fourth, which
  // goes to the lower index.
  const std::pair<int, double> moves[] = {{0, 0.6}, {10, 0.7}, {20, 0.7}, {30, 0.75}, {40, 0.8}, {50, 0.85}};
  for (const auto& [i, share] : moves) b.move(i, share);
  ASSERT_EQ(norm2(b.pos[10] - b.builtAt[10]), norm2(b.pos[20] - b.builtAt[20]));
  HotGrains hot;
  hot.reset(kBlock, 1);
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, true);
  ASSERT_EQ(hot.count[0], 4);
  std::vector<int> got(hot.list.begin(), hot.list.begin() + 4);
  EXPECT_EQ(got, (std::vector<int>{10, 30, 40, 50}));  // in index order
  for (int i = 0; i < kBlock; ++i) EXPECT_EQ(hot.flag[i], i == 10 || i == 30 || i == 40 || i == 50) << i;
}

TEST(HotGrains, WithoutValidPositionsNoneIsHot) {
  Block b(0.9);
  HotGrains hot;
  hot.reset(kBlock, 1);
  b.move(3, 0.9);
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, false);
  EXPECT_EQ(hot.count[0], 0);
}

// A hot grain's near-build position is NaN (its moves are checked against the list's skin):
// at the next build its move is taken from its own position at that build.
TEST(HotGrains, AHotGrainsMoveIsTakenFromItsOwnPosition) {
  Block b(0.1);
  b.move(5, 0.8);
  HotGrains hot;
  hot.reset(kBlock, 1);
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, true);
  ASSERT_EQ(hot.count[0], 1);
  // The build: grain 5's position kept in `at`, its near-build position not checked.
  hot.at[5] = b.pos[5];
  b.builtAt[5] = HotGrains::notChecked();
  EXPECT_TRUE(std::isnan(norm2(b.pos[5] - b.builtAt[5])));
  // The largest move of a step passes over it (std::max keeps its first argument).
  EXPECT_EQ(std::max(0.25, norm2(b.pos[5] - b.builtAt[5])), 0.25);
  // It slowed down: a small move since its own position, so it is cold again.
  b.pos[5] = hot.at[5] + Vec3{0.1 * kAllowed, 0, 0};
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, true);
  EXPECT_EQ(hot.count[0], 0);
  EXPECT_EQ(hot.flag[5], 0);
  // Still fast: it stays hot.
  hot.flag[5] = 1;
  b.pos[5] = hot.at[5] + Vec3{0.9 * kAllowed, 0, 0};
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, true);
  EXPECT_EQ(hot.count[0], 1);
}

// The hot grains' largest move against the list build's positions, per block.
TEST(HotGrains, LargestMoveOfTheHotGrains) {
  Block b(0.1);
  b.move(2, 0.7);
  b.move(9, 0.95);
  HotGrains hot;
  hot.reset(kBlock, 1);
  hot.choose(0, 0, kBlock, b.pos.data(), b.builtAt.data(), kAllowed2, true);
  ASSERT_EQ(hot.count[0], 2);
  const double m = 0.95 * kAllowed;
  EXPECT_NEAR(hot.maxMove2(0, 0, b.pos.data(), b.builtAt.data()), m * m, 1e-9 * m * m + 1e-15);
}
