#pragma once
// How many of the allowed threads step the scene. Two threads in lock-step (a barrier and a
// wait a step) lose badly when another process holds a core: a thread that is descheduled stalls the
// other at every barrier, for a scheduler's time slice each time. Since any thread count gives
// bit-identical results, the team can change at any time, so it is chosen by measurement: the
// step keeps timing its chunks, now and then runs a short probe (kProbeSteps) on the other team
// size (all allowed threads, or one), and switches when that is clearly faster. The start is a
// comparison of its own: kProbeSteps on one thread as the yardstick, then kProbeSteps on all of
// them, which stay unless clearly slower. Steps on trial (all threads at the start, and a
// probe) are stopped as soon as they have lost whatever the rest would take (`cutoff`), so on a
// busy machine the wrong team costs about a probe's length of one thread's time, not the many
// times more that its own steps would take. A trial can also win by luck, in a window where the
// other process is not running, so a team that wins one is on probation: the team it replaced
// comes back at the first chunk where the winner's mean over whole chunks (stalls included) no
// longer keeps it. Probes come at least every kMaxProbeSeconds of stepping, so that a large
// scene, whose chunks take long, does not stay for minutes on the wrong team after the load has
// changed; each probe that loses makes the next eight times rarer (down to one in
// kMaxProbeEvery chunks: a fraction of a percent of the steps), a probe that wins resets the
// interval. Before a trial of more threads the chooser asks how many cores are free now
// (setFreeCores, free_cores.h): with none free it skips the trial, which could only lose, and
// asks again kMinProbeEvery chunks later, the probes' interval unchanged; a machine that
// cannot say is probed as above. Since the count is a guess (a sample, host-wide in a
// container), a trial runs anyway after kMaxSkips skips in a row.
#include <algorithm>
#include <cstdint>
#include <limits>

namespace silodem {

class TeamChooser {
 public:
  static constexpr int kMinProbeEvery = 4, kMaxProbeEvery = 1024;  // chunks (of up to 200 steps)
  static constexpr int64_t kMinChunk = 40;    // steps; shorter chunks time too noisily
  static constexpr int64_t kProbeSteps = 50;  // steps a probe runs
  static constexpr double kSwitchBelow = 0.9;  // the other team must take < 90 % of the time
  static constexpr double kMaxProbeSeconds = 30;  // of stepping between probes, at most
  static constexpr int kMaxSkips = kMaxProbeEvery / kMinProbeEvery;  // trials skipped in a row

  // Cores free now, or -1 if unknown; null: never asked. Kept across reset().
  using FreeCores = int (*)();
  void setFreeCores(FreeCores freeCores) { freeCores_ = freeCores; }

  void reset(int allowed, bool adaptive) {
    allowed_ = std::max(1, allowed);
    adaptive_ = adaptive;
    active_ = allowed_;
    perStep_ = 0;
    onePerStep_ = 0;
    restartWindow();
    probeEvery_ = kMinProbeEvery;
    trial_ = Trial::None;
    onProbation_ = false;
    skips_ = 0;
  }
  // The team for the next `*steps` steps (the rest of a chunk); a probe shortens *steps.
  int next(int64_t* steps) {
    trial_ = Trial::None;
    if (!adaptive_ || allowed_ == 1) return active_;
    if (perStep_ == 0) {
      // The start: one thread first, as the yardstick, then all of them against it. Parts too
      // short to time run on all threads until a longer one comes.
      if (*steps < kMinChunk) return active_;
      if (onePerStep_ != 0 && skipForNoFreeCore()) {
        // The yardstick is in and no core is free for more threads: one thread, no trial.
        settle(1, onePerStep_);
        return active_;
      }
      *steps = std::min(*steps, kProbeSteps);
      trialSteps_ = *steps;
      trial_ = onePerStep_ == 0 ? Trial::Yardstick : Trial::Start;
      return trial_ == Trial::Yardstick ? 1 : allowed_;
    }
    if (*steps < kMinChunk || (sinceProbe_ < probeEvery_ && secondsSinceProbe_ < kMaxProbeSeconds)) return active_;
    if (onProbation_) {
      // A team that won a short trial has run a window of chunks with a mean that kept it
      // (record() ends the probation at the first chunk that does not): it stays.
      onProbation_ = false;
      return active_;
    }
    if (other() > active_ && skipForNoFreeCore()) {
      // No trial now, and no lost one either: ask again kMinProbeEvery chunks on.
      sinceProbe_ = std::max(0, probeEvery_ - kMinProbeEvery);
      return active_;
    }
    *steps = std::min(*steps, kProbeSteps);
    trialSteps_ = *steps;
    trial_ = Trial::Probe;
    return other();
  }
  // Seconds after which the steps next() gave have lost their comparison whatever the rest of
  // them takes, so the step may stop them there (`abandon`); infinite when nothing is on trial.
  double cutoff() const {
    const double steps = static_cast<double>(trialSteps_);
    if (trial_ == Trial::Start) return steps * onePerStep_ / kSwitchBelow;
    if (trial_ == Trial::Probe) return steps * kSwitchBelow * perStep_;
    return std::numeric_limits<double>::infinity();
  }
  // The chunk just run on `team` threads took `seconds` for `steps` steps.
  void record(int team, int64_t steps, double seconds) {
    if (steps < kMinChunk) return;
    const double perStep = seconds / static_cast<double>(steps);
    const Trial trial = trial_;
    trial_ = Trial::None;
    if (trial == Trial::Yardstick) {
      onePerStep_ = perStep;
      return;
    }
    if (trial == Trial::Start) {
      // All threads stay unless clearly slower than one, as a probe must be clearly faster.
      if (perStep < onePerStep_ / kSwitchBelow) {
        replaceOnProbation(team, perStep, 1, onePerStep_, onePerStep_ / kSwitchBelow);
        probeEvery_ = kMinProbeEvery;
      } else {
        settle(1, onePerStep_);
      }
      return;
    }
    if (trial == Trial::Probe) {
      if (perStep < kSwitchBelow * perStep_) {
        replaceOnProbation(team, perStep, active_, perStep_, perStep_);
      } else {
        lost();
      }
      return;
    }
    // The mean since the last probe, not a recent average: two threads beside a busy process
    // run near one thread's speed for a while and then stall for a time slice, and a probe
    // must weigh the stalls too.
    ++sinceProbe_;
    secondsSinceProbe_ += seconds;
    stepsSinceProbe_ += steps;
    perStep_ = secondsSinceProbe_ / static_cast<double>(stepsSinceProbe_);
    if (onProbation_ && !(perStep_ < keepBelow_)) {
      // The team that won a short trial does not keep up over whole chunks: the one it
      // replaced comes back, and the next trial of this one is eight times further off, as
      // after a lost probe.
      onProbation_ = false;
      active_ = replaced_;
      perStep_ = replacedPerStep_;
      restartWindow();
      probeEvery_ = std::min(8 * probeEveryBefore_, kMaxProbeEvery);
    }
  }
  // The steps on trial were stopped past cutoff(): they lost.
  void abandon() {
    const Trial trial = trial_;
    trial_ = Trial::None;
    if (trial == Trial::Start) settle(1, onePerStep_);
    if (trial == Trial::Probe) {
      lost();
    }
  }
  int active() const { return active_; }

 private:
  enum class Trial { None, Yardstick, Start, Probe };
  int other() const { return active_ == allowed_ ? 1 : allowed_; }
  // Whether to skip the trial of more threads about to run; a trial that runs ends the skips.
  bool skipForNoFreeCore() {
    if (freeCores_ && skips_ < kMaxSkips && freeCores_() == 0) {
      ++skips_;
      return true;
    }
    skips_ = 0;
    return false;
  }
  void settle(int team, double perStep) {
    active_ = team;
    perStep_ = perStep;
    restartWindow();
    probeEvery_ = kMinProbeEvery;
  }
  // `team` replaces `replaced` after a short trial, until a window of chunks says otherwise:
  // it stays if their mean is below `keepBelow` (seconds a step).
  void replaceOnProbation(int team, double perStep, int replaced, double replacedPerStep, double keepBelow) {
    onProbation_ = true;
    keepBelow_ = keepBelow;
    replaced_ = replaced;
    replacedPerStep_ = replacedPerStep;
    probeEveryBefore_ = probeEvery_;
    active_ = team;
    perStep_ = perStep;
    restartWindow();
    probeEvery_ = kMinProbeEvery;
  }
  void restartWindow() {
    sinceProbe_ = 0;
    secondsSinceProbe_ = 0;
    stepsSinceProbe_ = 0;
  }
  // A trial lost: a new window on the active team, and the next trial eight times further off.
  void lost() {
    restartWindow();
    probeEvery_ = std::min(8 * probeEvery_, kMaxProbeEvery);
  }
  FreeCores freeCores_ = nullptr;
  int skips_ = 0;  // trials skipped in a row for want of a free core
  int allowed_ = 1, active_ = 1;
  bool adaptive_ = true;
  Trial trial_ = Trial::None;
  bool onProbation_ = false;  // the active team won a short trial; its window decides
  int replaced_ = 1, probeEveryBefore_ = kMinProbeEvery;
  double replacedPerStep_ = 0, keepBelow_ = 0;
  int64_t trialSteps_ = kProbeSteps;  // the steps next() gave the trial
  double perStep_ = 0;     // seconds a step on the active team: the mean since the last probe
  double onePerStep_ = 0;  // seconds a step on one thread at the start
  double secondsSinceProbe_ = 0;
  int64_t stepsSinceProbe_ = 0;
  int sinceProbe_ = 0, probeEvery_ = kMinProbeEvery;
};

}  // namespace silodem
