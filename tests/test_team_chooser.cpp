// The choice of team size from chunk timings (engine/src/team_chooser.h), on made-up timings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <unistd.h>

#include "free_cores.h"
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

// 50,000 steps beside a busy process that makes a two-thread step `twoThreadCost` times one
// thread's. With `cut`, as the step runs them (Simulation::step): steps on trial go in slices
// of 2, 4, 8, ... steps and stop once they pass cutoff(). Returns the cost a step in one-thread
// steps.
double busyRunCost(TeamChooser& c, double twoThreadCost, bool cut, int* cuts) {
  double units = 0;
  int64_t total = 0;
  while (total < 50000) {
    int64_t steps = 200;
    const int team = c.next(&steps);
    const double perStep = team == 2 ? twoThreadCost : 1.0;
    const double cutoff = cut ? c.cutoff() : std::numeric_limits<double>::infinity();
    int64_t done = 0;
    double seconds = 0;
    bool stopped = false;
    int64_t slice = std::isfinite(cutoff) ? 2 : steps;
    while (done < steps) {
      const int64_t run = std::min(slice, steps - done);
      done += run;
      seconds += 1e-4 * run * perStep;
      if (seconds > cutoff && done < steps) {
        stopped = true;
        break;
      }
      slice *= 2;
    }
    units += done * perStep;
    total += done;
    if (stopped) {
      ++*cuts;
      c.abandon();
    } else {
      c.record(team, steps, seconds);
    }
  }
  return units / static_cast<double>(total);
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
// 15 s at 3,000 grains) cost at most 2 % more than one thread alone. The start compares 50
// steps on one thread with 50 on two, and lost probes back off eightfold: the wrong team runs
// 50 steps at the start and two 50-step probes later, 150 steps at six times the cost.
TEST(TeamChooser, BusyMachineFromTheStartCostsUnderTwoPercent) {
  TeamChooser c;
  c.reset(2, true);
  int cuts = 0;
  EXPECT_LT(busyRunCost(c, 6.0, false, &cuts), 1.02);
  EXPECT_EQ(c.active(), 1);
}

// Every call too short to time (fewer than kMinChunk steps): the start never runs, and every
// part runs on all threads, as before any measurement.
TEST(TeamChooser, ShortCallsFromTheStartKeepAllThreads) {
  TeamChooser c;
  c.reset(2, true);
  for (int k = 0; k < 1000; ++k) {
    int64_t steps = 10;
    EXPECT_EQ(c.next(&steps), 2);
    EXPECT_EQ(steps, 10);
    c.record(2, steps, 1e-4 * steps);
  }
  EXPECT_EQ(c.active(), 2);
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

// The same with trials cut short, beside a process that makes a two-thread step 40 times
// slower (a barrier waits out the other process's time slice): 50,000 steps still cost under
// 1 % more than one thread alone, since no trial runs on past what one thread would need.
TEST(TeamChooser, TrialsStopOnceLostOnAVeryBusyMachine) {
  TeamChooser c;
  c.reset(2, true);
  int cuts = 0;
  EXPECT_LT(busyRunCost(c, 40.0, true, &cuts), 1.01);
  EXPECT_EQ(c.active(), 1);
  EXPECT_GE(cuts, 2);  // the start's two-thread stretch and at least one probe
}

// An idle machine: the start keeps all threads (no trial is cut), and so do the probes.
TEST(TeamChooser, IdleMachineCutsNothing) {
  TeamChooser c;
  c.reset(2, true);
  for (int k = 0; k < 500; ++k) {
    int64_t steps = 200;
    const int team = c.next(&steps);
    const double seconds = 1e-4 * steps * (team == 2 ? 0.55 : 1.0);
    // The two-thread start stays well inside its cutoff; a one-thread probe may pass its
    // own (it loses), which the step would cut.
    if (team == 2) EXPECT_LT(seconds, c.cutoff());
    c.record(team, steps, seconds);
  }
  EXPECT_EQ(c.active(), 2);
}

// Two threads beside a busy process: most chunks run at one thread's speed or a little better,
// every fifth stalls for time slices (six times longer). Over time two threads cost 1.8 times
// one thread's; the chooser judges the team by its mean since the last probe, stalls included,
// and runs on one thread nearly throughout, lucky fast probes of two threads notwithstanding.
TEST(TeamChooser, StallingTwoThreadsLoseOnTheirMean) {
  TeamChooser c;
  c.reset(2, true);
  int calls = 0;
  const double onOne = runChunks(c, 3000, [&calls](int team) {
    if (team == 1) return 1.0;
    return ++calls % 5 == 0 ? 6.0 : 0.5;
  });
  EXPECT_EQ(c.active(), 1);
  EXPECT_GT(onOne, 0.9);
}

namespace {
int freeCoresForTest = 0;
int freeCoresFromTest() { return freeCoresForTest; }
int flickerCalls = 0;
int flickeringFreeCores() { return ++flickerCalls % 2; }  // 1, 0, 1, 0, ...

// Chunks run on two threads in `chunks` chunks beside a busy process (two threads: 6x).
int busyChunksOnTwo(TeamChooser& c, int chunks) {
  const double onOne = runChunks(c, chunks, [](int team) { return team == 2 ? 6.0 : 1.0; });
  return static_cast<int>(std::lround(chunks * (1 - onOne)));
}

// A chooser of two threads that asks `freeCores`.
TeamChooser askingChooser(TeamChooser::FreeCores freeCores) {
  TeamChooser c;
  c.setFreeCores(freeCores);
  c.reset(2, true);
  return c;
}
}  // namespace

// With no core free, a trial of more threads could only lose: none runs, at the start or
// later, for kMaxSkips asks in a row (about 1,000 chunks); after that the count may be wrong
// (a container sees the host), and a trial comes as rarely as lost probes do.
TEST(TeamChooser, NoFreeCoreRunsNoTrials) {
  freeCoresForTest = 0;
  TeamChooser c = askingChooser(&freeCoresFromTest);
  EXPECT_EQ(busyChunksOnTwo(c, 1000), 0);
  EXPECT_EQ(c.active(), 1);
  EXPECT_LE(busyChunksOnTwo(c, 4000), 4);
  EXPECT_EQ(c.active(), 1);
}

// A count stuck at zero on an idle machine still lets two threads win, now and then.
TEST(TeamChooser, ACountStuckAtZeroStillProbesNowAndThen) {
  freeCoresForTest = 0;
  TeamChooser c = askingChooser(&freeCoresFromTest);
  runChunks(c, 2 * TeamChooser::kMaxSkips * TeamChooser::kMinProbeEvery,
            [](int team) { return team == 2 ? 0.55 : 1.0; });
  EXPECT_EQ(c.active(), 2);
}

// A skipped trial is not a lost one, nor a reason to forget the lost ones: with a count that
// flickers, trials stay as rare as lost probes make them (one in up to 1,024 chunks).
TEST(TeamChooser, SkippedTrialsKeepTheBackoff) {
  TeamChooser c = askingChooser(&flickeringFreeCores);
  EXPECT_LE(busyChunksOnTwo(c, 5000), 10);
  EXPECT_EQ(c.active(), 1);
}

// When a core comes free, the next trial comes within the shortest interval and two threads
// win on an idle machine; a machine that cannot say (-1) is probed as before.
TEST(TeamChooser, AFreedCoreIsTriedSoon) {
  freeCoresForTest = 0;
  TeamChooser c = askingChooser(&freeCoresFromTest);
  auto idle = [](int team) { return team == 2 ? 0.55 : 1.0; };
  runChunks(c, 500, idle);  // idle cores, but the machine says none is free
  EXPECT_EQ(c.active(), 1);
  freeCoresForTest = 1;
  runChunks(c, TeamChooser::kMinProbeEvery + 2, idle);
  EXPECT_EQ(c.active(), 2);

  freeCoresForTest = -1;
  TeamChooser unknown = askingChooser(&freeCoresFromTest);
  runChunks(unknown, 100, [](int team) { return team == 2 ? 6.0 : 1.0; });
  EXPECT_EQ(unknown.active(), 1);
  runChunks(unknown, 600, idle);
  EXPECT_EQ(unknown.active(), 2);
}

// On Linux the count is read, not guessed: between none and all cores but the caller's.
TEST(FreeCores, LinuxGivesACountBelowTheCores) {
#ifdef __linux__
  const int free = silodem::freeCoresNow();
  EXPECT_GE(free, 0);
  EXPECT_LT(free, sysconf(_SC_NPROCESSORS_ONLN));
#else
  GTEST_SKIP() << "reads Linux's /proc";
#endif
}
