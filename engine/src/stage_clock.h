#pragma once
// Adds the wall time between laps to a stage's total; does nothing unless switched on, so the
// step pays one predictable branch a stage for the bench's breakdown.
#include <chrono>

namespace silodem {

class StageClock {
 public:
  explicit StageClock(bool on) : on_(on) {
    if (on_) last_ = Clock::now();
  }
  void lap(double& total) {
    if (!on_) return;
    const auto now = Clock::now();
    total += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  Clock::time_point last_{};
};

}  // namespace silodem
