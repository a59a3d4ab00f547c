// The choice of team size from chunk timings (engine/src/team_chooser.h), on made-up timings.
#include <gtest/gtest.h>

#include "team_chooser.h"

using silodem::TeamChooser;

namespace {

// Runs `chunks` chunks of 200 steps (a probe: 50), each taking `perStep(team)` units of 0.1 ms
// a step (a few thousand grains); returns the fraction of chunks run on one thread.
template <class Cost>
double runChunks(TeamChooser& c, int chunks, Cost perStep) {
  int onOne = 0;
  for (int k = 0; k < chunks; ++k) {
    int64_t steps = 200;
    const int team = c.next(&steps);
    onOne += team == 1;
    c.record(team, steps, 1e-4 * steps * perStep(team));
  }
  return static_cast<double>(onOne) / chunks;
}

}  // namespace

TEST(TeamChooser, IdleMachineKeepsAllThreadsAndProbesRarely) {
  TeamChooser c;
  c.reset(2, true);
  const double onOne = runChunks(c, 5000, [](int team) { return team == 2 ? 1.0 : 1.8; });
  EXPECT_EQ(c.active(), 2);
  EXPECT_LT(onOne, 0.01);  // probes back off to one chunk in 256
}

TEST(TeamChooser, BusyMachineMovesToOneThreadAndBack) {
  TeamChooser c;
  c.reset(2, true);
  runChunks(c, 100, [](int team) { return team == 2 ? 6.0 : 1.0; });  // another process on a core
  EXPECT_EQ(c.active(), 1);
  const double onOne = runChunks(c, 5000, [](int team) { return team == 2 ? 6.0 : 1.0; });
  EXPECT_GT(onOne, 0.99);
  runChunks(c, 600, [](int team) { return team == 2 ? 0.55 : 1.0; });  // the other process ended
  EXPECT_EQ(c.active(), 2);
}

// The "never slower than one thread" on a busy machine: 50,000 steps (a run of about
// 15 s at 3,000 grains) cost at most 2 % more than one thread alone. The first stretch and the
// first probe are 50 steps each, and lost probes back off eightfold: the wrong team runs
// 50 steps at the start and two 50-step probes later, 150 steps at six times the cost.
TEST(TeamChooser, BusyMachineFromTheStartCostsUnderTwoPercent) {
  TeamChooser c;
  c.reset(2, true);
  double units = 0;
  int64_t total = 0;
  while (total < 50000) {
    int64_t steps = 200;
    const int team = c.next(&steps);
    const double perStep = team == 2 ? 6.0 : 1.0;
    units += steps * perStep;
    total += steps;
    c.record(team, steps, 1e-4 * steps * perStep);
  }
  EXPECT_EQ(c.active(), 1);
  EXPECT_LT(units / static_cast<double>(total), 1.02);
}

TEST(TeamChooser, SmallGainsOrShortChunksDoNotSwitch) {
  TeamChooser c;
  c.reset(2, true);
  runChunks(c, 2000, [](int team) { return team == 2 ? 1.0 : 0.95; });  // within the 10 % margin
  EXPECT_EQ(c.active(), 2);
  for (int k = 0; k < 1000; ++k) {
    int64_t steps = 10;
    const int team = c.next(&steps);
    EXPECT_EQ(team, 2);  // no probes on chunks too short to time
    c.record(team, steps, 1e-4 * steps * (team == 2 ? 6.0 : 1.0));
  }
  EXPECT_EQ(c.active(), 2);
}

TEST(TeamChooser, FixedTeamNeverSwitches) {
  TeamChooser c;
  c.reset(3, false);
  runChunks(c, 1000, [](int team) { return team == 3 ? 6.0 : 1.0; });
  EXPECT_EQ(c.active(), 3);
}

// A large scene: a chunk of 200 steps takes 2 s on two threads. Probes still come at least
// every 30 s of stepping, not every 256 chunks (over eight minutes).
TEST(TeamChooser, LongChunksStillProbeEveryHalfMinute) {
  TeamChooser c;
  c.reset(2, true);
  int probes = 0;
  for (int k = 0; k < 600; ++k) {  // 20 minutes of stepping
    int64_t steps = 200;
    const int team = c.next(&steps);
    probes += team == 1;
    c.record(team, steps, steps * (team == 2 ? 0.01 : 0.018));
  }
  EXPECT_EQ(c.active(), 2);
  EXPECT_GE(probes, 35);  // one at least every 15 chunks (30 s)
  EXPECT_LE(probes, 50);
}
