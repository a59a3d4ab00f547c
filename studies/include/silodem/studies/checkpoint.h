#pragma once
// Checkpoints: a long study writes its whole position every checkpoint_interval seconds of wall
// time, atomically, to <out>/checkpoint.state, so that `silodem resume <out>` continues it and
// ends with the same result.json numbers as a run that was never stopped (bit-identical on the
// same thread count).
//
// What makes that work:
//  - A checkpoint only reads the state. The phases step in chunks of at most kChunkSteps and
//    poll between chunks; splitting Simulation::step() calls changes nothing in the trajectory.
//  - Every event of a phase (series sample, snapshot, insertion batch, settle check) is at an
//    integer step count, and the checkpoint holds those counters, so a resumed phase re-enters
//    its loop exactly where the written one was.
//  - Doubles go into the JSON header losslessly (shortest round-trip text; NaN and infinities
//    as strings), the pour's random generator as its full text state.
//  - A state is written only after it passed the engine's checks (NaN, overlap) and the
//    kinetic-energy bound below, so the last checkpoint is always a good one.
//
// Replicas side by side (study.h, replicaLanes) write one such file a lane, each with its own
// Checkpointer: <out>/checkpoint-lane<l>.state holds that lane's position and its replicas'
// results; <out>/checkpoint.state then holds only what the study's lanes share (the config,
// the packing cache, the sessions so far), written at each session's start.
//
// File layout: magic "SILODEMC", format version, the number of embedded states, then each as
// (length, bytes of a state file, see state_file.h: its own header and checksum), then an
// FNV-1a 64 checksum of everything before it. The first embedded state is the simulation now
// and its header is the checkpoint's header; the others are states a phase keeps for later
// measurements (a wall run's stop snapshot).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/engine/simulation.h"
#include "silodem/studies/state_file.h"

namespace silodem::studies {

// Steps between two polls (checkpoint due? stop requested? energy sane?) inside a phase.
inline constexpr int64_t kChunkSteps = 200;

inline constexpr const char* kCheckpointFileName = "checkpoint.state";

struct CheckpointData {
  nlohmann::json header;           // {"kind": "checkpoint", "format": 1, "study": {...}, "phase": {...}}
  EngineState state;               // the simulation now (empty between phases)
  std::vector<EngineState> kept;   // states the phase needs later
};

std::string encodeCheckpoint(const CheckpointData& data);
// Throws StateFileError naming `what` (usually the path) and the defect: truncation, a flipped
// bit (checksum), a file that is not a checkpoint (a packing file, say), or a header that lacks
// what a checkpoint must hold.
CheckpointData decodeCheckpoint(const std::string& bytes, const std::string& what);

void saveCheckpointFile(const std::string& path, const CheckpointData& data);
CheckpointData loadCheckpointFile(const std::string& path);

// Where one phase continues from: its part of the header, the simulation, the kept states.
struct PhaseResume {
  std::string source;  // the checkpoint file, for messages
  nlohmann::json phase;
  EngineState state;
  std::vector<EngineState> kept;
};

// Decides when to write and writes. Owned by the study runner, handed to each phase.
// For tests of crash recovery, SILODEM_TEST_CRASH_AFTER_CHECKPOINT=TAG:K in the environment
// ends the process abruptly (std::_Exit(137), as a SIGKILL would) right after the K-th
// checkpoint of phase TAG ("start", "pour", "settle", "between", "move", "relax").
class Checkpointer {
 public:
  // `interval`: s of wall time between checkpoints within a phase; `stopRequested` (may be
  // empty) is polled at every chunk boundary.
  Checkpointer(std::string path, double interval, std::function<bool()> stopRequested);

  // The study-level part of every checkpoint; the runner keeps it current between phases.
  nlohmann::json study = nlohmann::json::object();
  // Called on `study` just before each write (to refresh, say, the wall seconds); may be empty.
  std::function<void(nlohmann::json&)> beforeWrite;

  // At a chunk boundary: the interval has passed since the last write, or a stop was requested.
  bool due() const;
  bool stopRequested() const;
  // Writes {study, phase} with the simulation `state` and the `kept` states. When a stop was
  // requested, throws StopRequested afterwards (so the caller's loop ends there).
  void write(const nlohmann::json& phase, const EngineState& state,
             const std::vector<const EngineState*>& kept = {});
  // Between phases: no simulation.
  void write(const nlohmann::json& phase);

  const std::string& path() const { return path_; }
  int written() const { return written_; }
  std::string lastDescription() const { return last_; }  // "phase settle, step 123400", or "none"

 private:
  std::string path_;
  double interval_;
  std::function<bool()> stop_;
  double lastWrite_;  // steady clock, s
  int written_ = 0;
  std::string last_ = "none";
};

// ---- Lossless numbers in JSON ----------------------------------------------------------------

nlohmann::json exactNumber(double v);           // a number, or "NaN" / "Infinity" / "-Infinity"
double readExactNumber(const nlohmann::json& j);  // the inverse; throws StateFileError otherwise

// ---- The checks a state passes before it may be checkpointed ---------------------------------

// A run whose kinetic energy per mobile grain exceeds `limit` (mgd) has blown up: throws
// NumericalFailure naming `where`, the step, the fastest particle and the energy.
void checkKineticEnergy(const Simulation& sim, double limit, const std::string& where);

// The bound used by the pour and the wall runs: ten times the most a grain could have from
// falling from the top of the scene (zTop, d) plus moving at the fastest speed put in (d/tau):
// 10 (zTop + 1 + v^2/2) mgd.
double kineticEnergyLimit(double zTop, double speed);

}  // namespace silodem::studies
