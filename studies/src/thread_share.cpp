#include "silodem/studies/thread_share.h"

namespace silodem::studies {

ThreadShare::ThreadShare(int threads, int lanes) : base_(lanes), running_(lanes, true) {
  for (int l = 0; l < lanes; ++l) base_[l] = threads / lanes + (l < threads % lanes ? 1 : 0);
}

int ThreadShare::of(int lane) const {
  std::lock_guard<std::mutex> g(m_);
  int freed = 0, running = 0, rank = 0;  // rank: running lanes before this one
  for (size_t l = 0; l < base_.size(); ++l) {
    if (!running_[l]) {
      freed += base_[l];
    } else {
      if (static_cast<int>(l) < lane) ++rank;
      ++running;
    }
  }
  if (!running_[lane]) return base_[lane];
  return base_[lane] + freed / running + (rank < freed % running ? 1 : 0);
}

void ThreadShare::finished(int lane) {
  std::lock_guard<std::mutex> g(m_);
  running_[lane] = false;
}

}  // namespace silodem::studies
