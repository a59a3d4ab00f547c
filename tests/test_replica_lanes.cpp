// Replicas side by side: how many run at once, and how the study's threads are shared among
// them (the results themselves are compared with replicas in a row in test_cli.cpp).
#include <gtest/gtest.h>

#include "silodem/studies/study.h"
#include "silodem/studies/thread_share.h"

using namespace silodem::studies;

namespace {

int lanes(int atOnce, int replicas, int threads) {
  StudyConfig c;
  c.replicas_at_once = atOnce;
  c.packing.replicas = replicas;
  c.threads = threads;
  return replicaLanes(c);
}

}  // namespace

TEST(ReplicaLanes, AsManyAsTheThreadsTheReplicasAndTheCapAllow) {
  EXPECT_EQ(lanes(100, 2, 2), 2);   // the quick default: one replica a core
  EXPECT_EQ(lanes(100, 3, 2), 2);
  EXPECT_EQ(lanes(100, 1, 16), 1);  // one replica gets every thread
  EXPECT_EQ(lanes(100, 5, 1), 1);   // one thread: in a row
  EXPECT_EQ(lanes(1, 8, 16), 1);    // the cap: in a row
  EXPECT_EQ(lanes(4, 10, 16), 4);
}

TEST(ThreadShare, SplitsTheThreadsAndHandsAFinishedLanesCoresOn) {
  ThreadShare two(2, 2);
  EXPECT_EQ(two.of(0), 1);
  EXPECT_EQ(two.of(1), 1);
  two.finished(1);
  EXPECT_EQ(two.of(0), 2);
  EXPECT_EQ(two.of(1), 1);  // a finished lane keeps its own count; it no longer steps

  ThreadShare seven(7, 3);  // 3 + 2 + 2
  EXPECT_EQ(seven.of(0) + seven.of(1) + seven.of(2), 7);
  EXPECT_EQ(seven.of(0), 3);
  EXPECT_EQ(seven.of(1), 2);
  seven.finished(1);  // its 2 go one each to lanes 0 and 2
  EXPECT_EQ(seven.of(0), 4);
  EXPECT_EQ(seven.of(2), 3);
  seven.finished(0);
  EXPECT_EQ(seven.of(2), 7);

  ThreadShare odd(5, 2);  // 3 + 2
  odd.finished(0);
  EXPECT_EQ(odd.of(1), 5);
}
