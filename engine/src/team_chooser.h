#pragma once
// How many of the allowed threads step the scene. Two threads in lock-step (two barriers a
// step) lose badly when another process holds a core: a thread that is descheduled stalls
// the other at every barrier. Since any thread count gives bit-identical results, the team can
// change at any time, so it is chosen by measurement: the step keeps timing its chunks, now
// and then runs a short probe (kProbeSteps) on the other team size (all allowed threads, or
// one), and switches when that is clearly faster. The first stretch is as short as a probe
// and the first probe follows it, so a busy machine costs the wrong team one probe's length
// (100 steps), not whole chunks; then at least every kMaxProbeSeconds of stepping, so that a
// large scene, whose chunks take long, does not stay for minutes on the wrong team after the
// load has changed; each probe that loses makes the next eight times rarer (down to one in
// kMaxProbeEvery chunks: a fraction of a percent of the steps), a probe that wins resets the
// interval.
#include <algorithm>
#include <cstdint>

namespace silodem {

class TeamChooser {
 public:
  static constexpr int kFirstProbe = 1, kMinProbeEvery = 4, kMaxProbeEvery = 1024;  // chunks (of up to 200 steps)
  static constexpr int64_t kMinChunk = 40;    // steps; shorter chunks time too noisily
  static constexpr int64_t kProbeSteps = 50;  // steps a probe runs
  static constexpr double kSwitchBelow = 0.9;  // the other team must take < 90 % of the time
  static constexpr double kMaxProbeSeconds = 30;  // of stepping between probes, at most

  void reset(int allowed, bool adaptive) {
    allowed_ = std::max(1, allowed);
    adaptive_ = adaptive;
    active_ = allowed_;
    perStep_ = 0;
    sinceProbe_ = 0;
    secondsSinceProbe_ = 0;
    probeEvery_ = kFirstProbe;
    probing_ = false;
  }
  // The team for the next `*steps` steps (the rest of a chunk); a probe shortens *steps.
  int next(int64_t* steps) {
    if (adaptive_ && allowed_ > 1 && perStep_ == 0) *steps = std::min(*steps, kProbeSteps);
    probing_ = adaptive_ && allowed_ > 1 && *steps >= kMinChunk && perStep_ > 0 &&
               (sinceProbe_ >= probeEvery_ || secondsSinceProbe_ >= kMaxProbeSeconds);
    if (!probing_) return active_;
    *steps = std::min(*steps, kProbeSteps);
    return other();
  }
  // The chunk just run on `team` threads took `seconds` for `steps` steps.
  void record(int team, int64_t steps, double seconds) {
    if (steps < kMinChunk) return;
    const double perStep = seconds / static_cast<double>(steps);
    if (probing_ && team != active_) {
      probing_ = false;
      sinceProbe_ = 0;
      secondsSinceProbe_ = 0;
      if (perStep < kSwitchBelow * perStep_) {
        active_ = team;
        perStep_ = perStep;
        probeEvery_ = kMinProbeEvery;
      } else {
        probeEvery_ = std::min(8 * probeEvery_, kMaxProbeEvery);
      }
      return;
    }
    perStep_ = perStep_ == 0 ? perStep : 0.7 * perStep_ + 0.3 * perStep;
    ++sinceProbe_;
    secondsSinceProbe_ += seconds;
  }
  int active() const { return active_; }

 private:
  int other() const { return active_ == allowed_ ? 1 : allowed_; }
  int allowed_ = 1, active_ = 1;
  bool adaptive_ = true, probing_ = false;
  double perStep_ = 0;  // seconds a step on the active team, smoothed
  double secondsSinceProbe_ = 0;
  int sinceProbe_ = 0, probeEvery_ = kFirstProbe;
};

}  // namespace silodem
