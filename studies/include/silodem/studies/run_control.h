#pragma once
// What a long study phase reports and obeys while it runs: progress for the user, and a stop
// request (SIGINT/SIGTERM). Plain callbacks; every one may be empty.
#include <functional>
#include <stdexcept>
#include <string>

namespace silodem::studies {

struct Progress {
  std::string phase;        // "pour", "settle", "move v_s=+0.1", "relax v_s=+0.1"
  double simTime = 0;       // tau within the phase
  double wallDistance = 0;  // d
  double fraction = 0;      // 0..1 of the phase (settling: of its time bound)
  double rate = 0;          // particle-steps per second over the phase so far
  double etaSeconds = -1;   // < 0 unknown
  double kineticEnergy = -1;  // mgd a grain at the last check of a settle or relax; < 0 none
};

struct RunControl {
  std::function<void(const Progress&)> progress;
  double progressInterval = 2;  // s of wall time between reports
  // Polled between chunks of steps (a SIGINT/SIGTERM handler sets the flag behind it): true
  // makes the run write a checkpoint and throw StopRequested.
  std::function<bool()> stopRequested;
  // Polled between chunks of steps: the threads the run may use from now on (empty: the
  // config's). Replicas side by side hand a finished replica's cores to those still running;
  // any thread count gives the same trajectory bit for bit.
  std::function<int()> threads;
};

// Between chunks: gives `sim` the thread count `control.threads` says, if it says another.
template <class Sim> void applyThreads(const RunControl& control, Sim& sim) {
  if (!control.threads) return;
  const int t = control.threads();
  if (t >= 1 && t != sim.config().threads) sim.setThreads(t);
}

// A study that cannot reach its goal as configured (e.g. the packing does not settle).
struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The simulation went numerically wrong; the message says step, particle and quantity.
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A stop was requested and honoured: the checkpoint named in what() was written first.
struct StopRequested : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace silodem::studies
