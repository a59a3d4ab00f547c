#pragma once
// The DEM engine's public face: build a scene, step it, read observables and contacts,
// save and restore its complete state. Nothing here parses text or knows about studies.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "silodem/engine/contact_params.h"
#include "silodem/engine/engine_aids.h"
#include "silodem/engine/particles.h"
#include "silodem/engine/vec3.h"
#include "silodem/engine/wall_program.h"

namespace silodem {

struct SceneConfig {
  double cylinderRadius = 10;  // R, d; <= 0 means no side wall
  bool hasFloor = true;        // flat floor at floorZ under the base
  double floorZ = 0;
  double dt = 1e-4;            // tau
  Vec3 gravity{0, 0, -1};      // g along -z
  ContactParams contact;
  double skin = 0.3;           // Verlet skin, d
  int threads = 1;             // OpenMP threads step() may use (see Simulation::setThreads)
};

// The widest second skin, d: each step tests only the listed pairs within it (engine/README.md).
// It changes no result, only the speed; capped at SceneConfig::skin. Wide enough that grains
// falling at a few d/tau rebuild the near entries only every 10 to 20 steps. At each near build
// the engine halves or doubles it, down to a sixteenth, as the counts of pairs and the grains'
// moves say is cheaper (engine/src/near_skin.h): a pile at rest runs narrower.
inline constexpr double kNearSkin = 0.02;

// A contact as seen from outside the engine, for stress, zeta and wall measurements.
enum class ContactKind : int8_t { Pair = 0, SideWall = 1, Floor = 2 };
struct ContactRecord {
  ContactKind kind;
  int32_t i;      // particle index
  int32_t j;      // partner particle index, or -1 for a wall
  Vec3 branch;    // r_i - r_j for pairs; for walls: from the contact point to the centre of i
  Vec3 force;     // total contact force on i
  double fn;      // |F_n|
  double ft;      // |F_t|
  double overlap; // delta
};

struct Observables {
  double time = 0;
  double kineticTranslational = 0;  // sum 1/2 m v^2 over mobile particles, mgd
  double kineticRotational = 0;     // sum 1/2 I w^2, mgd
  double maxOverlap = 0;            // largest delta of any contact, d
  double baseLoad = 0;              // vertical force on floor and base particles, mg (downward positive)
  double sideWallLoad = 0;          // vertical force of the particles on the side wall, mg (downward positive)
  double wallDisplacement = 0;      // side wall z shift since the program start, d
  double wallVelocity = 0;
  int64_t mobileCount = 0;
  double mobileMass = 0;
};

// Complete restartable state: enough to continue bit-identically (on any thread count).
// Particles, springs and positions are in the order the particles were added (index = the
// index of particles()); `order` is how the engine stores them internally (see spatial order),
// so that a continuation sums forces in the same order as the run that saved the state.
struct EngineState {
  ParticleArrays particles;
  std::vector<int32_t> order;   // internal slot -> particle index; empty: not known
  double time = 0;
  double programStart = 0;
  WallProgram program;
  int64_t stepCount = 0;
  // neighbour bookkeeping: positions at the last list build, and the tangential springs
  std::vector<Vec3> buildPos;
  struct PairSpring { int32_t i, j; Vec3 s; };
  std::vector<PairSpring> pairSprings;
  std::vector<Vec3> sideWallSprings, floorSprings;  // per particle (empty if frictionless)
  int64_t rebuildCount = 0;
};

// Wall time of each stage of the step, summed since timing was switched on (bench only).
// stageTimings() gives thread 0's; threadStageTimings() each thread's stages within the steps
// (drift, nearBuild, pairForces, walls, kick and the two waits), with `steps` the steps that
// thread ran (a team may change size). The waits: at the barrier for all the other threads,
// and before the gather for the earlier threads' pair forces.
struct StageTimings {
  double drift = 0, rebuild = 0, nearBuild = 0, pairForces = 0, walls = 0, kick = 0, checks = 0;
  double barrierWait = 0, flagWait = 0;
  int64_t steps = 0, rebuilds = 0, nearBuilds = 0;
  int64_t hotGrains = 0;  // hot grains over all near builds (engine/src/hot_grains.h)
  // Spatial renumberings due (every 1,000 steps and after grains were added): done, and found
  // already in order (then nothing is rebuilt).
  int64_t renumberings = 0, renumberingsInOrder = 0;
  double nearSkin = 0;  // d: the second skin's width in force when read (engine/src/near_skin.h)
};

struct NumericalError {
  std::string quantity;  // "NaN position", "overlap", ...
  int64_t step = 0;
  int64_t particleId = -1;
  double value = 0;
  double limit = 0;
  std::string message() const;
};

// The instruction-set features the engine was compiled with (e.g. "avx512 fma"): floating
// point results, and with them bit-identity, hold between builds of the same features only.
const char* engineIsa();

class Simulation {
 public:
  // `aids`: test and benchmark switches (engine_aids.h); a study never sets them.
  explicit Simulation(const SceneConfig& config, const EngineAids& aids = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // Adds a sphere of the given radius and mass; immobile spheres form the rough base.
  size_t addParticle(Vec3 pos, double radius, double mass, bool immobile = false,
                     Vec3 vel = {}, Vec3 omega = {});

  // Sets every mobile grain's force and torque to those of the current positions, velocities
  // and springs (its weight plus its contacts; springs unchanged), as LAMMPS does at the setup
  // of a run. A step kicks with the forces the last step left; after addParticle of a grain in
  // contact, or a state whose springs were changed, call this first. Cold path (contacts()).
  void refreshForces();

  // Starts the side wall program at the current time.
  void setWallProgram(const WallProgram& program);

  // Advances n steps. Returns false and fills `error` (if given) as soon as a state goes
  // numerically wrong: NaN/inf, an overlap above maxOverlapAllowed (d, default 0.1) or a grain
  // faster than maxSpeedAllowed (d/tau, default 50). Checked every 200 steps and at the end.
  bool step(int64_t n, NumericalError* error = nullptr);

  const ParticleArrays& particles() const;
  const SceneConfig& config() const;
  double time() const;
  int64_t stepCount() const;
  int64_t rebuildCount() const;
  int64_t neighborEntries() const;
  int64_t nearEntries() const;  // the list's entries within the second skin at its last build
  Observables observe() const;
  std::vector<ContactRecord> contacts() const;
  double elasticEnergy() const;        // sum of spring energies in contacts, mgd
  double potentialEnergy() const;      // gravitational, relative to z = 0, mgd

  void setMaxOverlapAllowed(double d);
  void setMaxSpeedAllowed(double v);
  // At most `threads` OpenMP threads step the scene. By default the engine times its steps and
  // runs on one thread while that is clearly faster (a busy machine); the result is the same
  // bit for bit on any number of threads. setAdaptiveThreads(false) always uses them all.
  void setThreads(int threads);
  void setAdaptiveThreads(bool on);
  int activeThreads() const;  // the team the steps run on now

  // Bench aids: per-stage wall times (off by default; switching on resets them), and the
  // bytes the engine holds for this scene.
  void setStageTiming(bool on);
  StageTimings stageTimings() const;
  std::vector<StageTimings> threadStageTimings() const;  // one per thread the steps may run on
  size_t memoryBytes() const;

  EngineState saveState() const;
  void loadState(const EngineState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace silodem
