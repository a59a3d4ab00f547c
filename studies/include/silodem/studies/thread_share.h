#pragma once
// The threads of replicas side by side (study.h, replicaLanes). Lane l starts with its share of
// the study's threads, the first `threads % lanes` lanes one more. When a lane has no replica
// left, its cores go to the lanes still running, so a replica count the lanes do not divide
// leaves no core idle at the end. Any thread count gives the same trajectory bit for bit, so
// this moves only the speed. Safe to call from the lanes' threads.
#include <mutex>
#include <vector>

namespace silodem::studies {

class ThreadShare {
 public:
  ThreadShare(int threads, int lanes);
  // The threads lane `lane` may use now.
  int of(int lane) const;
  // Lane `lane` has no replica left: its threads go to the others.
  void finished(int lane);

 private:
  mutable std::mutex m_;
  std::vector<int> base_;
  std::vector<bool> running_;
};

}  // namespace silodem::studies
