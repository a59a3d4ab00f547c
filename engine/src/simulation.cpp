#include "silodem/engine/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <omp.h>

#include "contact_law.h"
#include "force_blocks.h"
#include "free_cores.h"
#include "hot_grains.h"
#include "near_list.h"
#include "near_skin.h"
#include "headroom.h"
#include "neighbor_list.h"
#include "pair_kernel.h"
#include "side_wall_kernel.h"
#include "spatial_order.h"
#include "step_flags.h"
#include "thread_pages.h"
#include "stage_clock.h"
#include "team_chooser.h"
#include "walls.h"

namespace silodem {

std::string NumericalError::message() const {
  std::ostringstream s;
  s << "numerical failure at step " << step << ": " << quantity;
  if (particleId >= 0) s << " of particle " << particleId;
  s << " = " << value;
  if (limit > 0) s << " (limit " << limit << ")";
  return s.str();
}

const char* engineIsa() {
  // Fused multiply-adds change the last bits of almost every force; the vector width does not
  // (no sum is vectorised across contacts), but is reported for the record.
  return ""
#if defined(__AVX512F__)
         "avx512 "
#elif defined(__AVX2__)
         "avx2 "
#elif defined(__x86_64__)
         "x86-64 "
#else
         "other "
#endif
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
         "fma";
#else
         "no-fma";
#endif
}

// Wall flags of a candidate grain: which walls it may touch before the next list build.
enum : uint8_t { kNearSide = 1, kNearFloor = 2 };

struct Simulation::Impl {
  SceneConfig cfg;
  EngineAids aids;
  // Particle state in the engine's own order (spatial order, mobile grains first); `order`
  // maps a slot to the index the outside knows the particle by (its insertion index).
  EngineParticles p;
  std::vector<int32_t> order, slotOf;
  int nMobile = 0;             // slots [0, nMobile) hold the mobile grains (once ordered)
  NeighborList list;
  ForceBlocks blocks;
  NearList near;  // the list's entries within the second skin (near_list.h)
  NearSkinChooser nearSkin;  // its width, chosen at each near build (near_skin.h)
  HotGrains hot;             // grains whose list pairs are all near entries (hot_grains.h)
  // Steps since the near build and the largest squared move since it, as of the last step;
  // -1 steps when the near entries were out of date at that step (no move is known).
  int64_t nearAge = -1;
  double nearSeen2 = 0;
  std::vector<NearSkinChooser::Counts> nearCounts;  // per thread, of its blocks at the near build
  ThreadPages<Vec3> ownSums;  // per thread, the pair stage's scratch (pair_kernel.h), all zero
  CylinderWall side;  // its springs and last vertical forces per slot (walls.h)
  PlaneWall floor;
  std::vector<int32_t> wallCand;             // slots that may touch a wall before the next build
  std::vector<uint8_t> wallFlags;            // per slot: kNearSide | kNearFloor
  int32_t candStart[ForceBlocks::kBlocks + 1] = {};  // first candidate of each block
  ThreadPages<double> threadMax;             // per thread: the largest moves of the step (runSteps)
  StepFlags pairDone;                        // per thread: the last step of its pair forces
  StepFlags arrived;                         // per thread: the last barrier of the region it reached
  WallProgram program;
  double programStart = 0;
  double time = 0;
  int64_t steps = 0;
  bool listDirty = true;
  double maxOverlapAllowed = 0.1;
  double maxSpeedAllowed = 50;
  LawConstants lc{};
  bool pairFriction = false, wallFriction = false;
  // All grains one radius and all mobile grains one mass: the kernels use constants.
  bool uniform = false;
  double uRadius = 0, uMass = 0, uInvMass = 0, uInvInertia = 0;
  bool timing = false;
  StageTimings times;                    // the stages outside the steps' region, and its counts
  ThreadPages<StageTimings> threadTimes;  // per thread, its stages within the region
  // The outside view (insertion order), refreshed when read after a change.
  mutable ParticleArrays pub;
  mutable bool pubStale = true;
  // scratch for reordering
  std::vector<int32_t> newIndex_;
  SpringSeeds seeds_;

  // Steps completed; whether the run stopped for a list build, and if so whether the grains
  // moved too far for the list to hold (else the build only renumbers).
  struct RunResult { int64_t completed = 0; bool needRebuild = false; bool moved = false; };
  using RunFn = RunResult (*)(Impl&, int64_t, bool);
  RunFn runFn = nullptr;

  void configure();
  void resetNearSkin();  // the second skin's width back to its start (near_skin.h)
  void classify();
  void ensureSizes();
  void rebuild(bool reorder, bool fromNow);
  bool reorderParticles();  // false: already in spatial order, nothing renumbered
  void findWallCandidates();
  void placeThreadBoundaryOnLines();
  TeamChooser teams;
  int team = 1;  // threads of the chunk being run (see TeamChooser)
  bool adaptiveTeam = true;
  template <NormalLaw L, bool PF, bool WF, bool RotAlways, bool U>
  static RunResult runSteps(Impl& s, int64_t maxSteps, bool startAtForces);
  template <NormalLaw L, bool PF, bool WF, bool Update>
  void wallContacts(int i, uint8_t near, double vWall, Vec3& F, Vec3& T, ContactRecord* rec, int* nrec);
  template <NormalLaw L, bool WF, bool Update>
  void floorContact(int i, uint8_t near, Vec3& F, Vec3& T, ContactRecord* rec, int* nrec);
  double wallVelocity() const { return program.velocity(time - programStart); }
  bool check(NumericalError* err) const;
  double maxOverlap() const;
  static constexpr int64_t kReorderEvery = 1000;
  static bool reorderDue(int64_t step);
  const ParticleArrays& outside() const;
};

void Simulation::Impl::configure() {
  const ContactParams& c = cfg.contact;
  lc = {c.kn, c.kt, c.gamma_n, c.gamma_t, cfg.dt, 1.0 / c.d_ref};
  pairFriction = c.pairFriction() || aids.extraWork.tangential;
  wallFriction = (c.wallFriction() || aids.extraWork.tangential) && (cfg.cylinderRadius > 0 || cfg.hasFloor);
  list.keepShear = pairFriction;
  list.listImmobilePairs = aids.extraWork.immobilePairs;
  side.radius = cfg.cylinderRadius;
  floor.exists = cfg.hasFloor;
  floor.z = cfg.floorZ;
  resetNearSkin();
  classify();
}

// Picks the specialised step: the law, which frictional parts exist and whether grain
// properties are constants are fixed here, once, so the step runs loops without branches on
// them. (Rotation is integrated whenever there is friction; RotAlways only matters for the
// frictionless kernels.)
void Simulation::Impl::classify() {
  const size_t n = p.size();
  uniform = n > 0 && !aids.extraWork.perGrainProperties && !aids.extraWork.immobilePairs;
  bool anyMobile = false;
  for (size_t i = 0; i < n && uniform; ++i) {
    if (p.radius[i] != p.radius[0]) uniform = false;
    if (p.immobile[i]) continue;
    if (!anyMobile) {
      anyMobile = true;
      uMass = p.mass[i]; uInvMass = p.invMass[i]; uInvInertia = p.invInertia[i];
    } else if (p.mass[i] != uMass || p.invMass[i] != uInvMass || p.invInertia[i] != uInvInertia) {
      uniform = false;
    }
  }
  if (uniform) uRadius = p.radius[0];
  const bool rot = aids.extraWork.rotation;
  auto pick = [&](auto law, auto u) -> RunFn {
    constexpr NormalLaw L = decltype(law)::value;
    constexpr bool U = decltype(u)::value;
    if (pairFriction) return wallFriction ? &runSteps<L, true, true, false, U> : &runSteps<L, true, false, false, U>;
    if (wallFriction) return &runSteps<L, false, true, false, U>;
    return rot ? &runSteps<L, false, false, true, U> : &runSteps<L, false, false, false, U>;
  };
  using Hooke = std::integral_constant<NormalLaw, NormalLaw::Hooke>;
  using Hertz = std::integral_constant<NormalLaw, NormalLaw::Hertz>;
  if (cfg.contact.law == NormalLaw::Hertz)
    runFn = uniform ? pick(Hertz{}, std::true_type{}) : pick(Hertz{}, std::false_type{});
  else
    runFn = uniform ? pick(Hooke{}, std::true_type{}) : pick(Hooke{}, std::false_type{});
}

void Simulation::Impl::ensureSizes() {
  const size_t n = p.size();
  if (wallFriction) {
    side.springs.resize(n);
    floor.springs.resize(n);
  }
  side.fz.resize(n);
  floor.fz.resize(n);
  wallFlags.resize(n);
}

void Simulation::Impl::resetNearSkin() {
  // The second skin no wider than the list's own (with skin 0 both are empty); as wide as the
  // list's, the near entries are all of them.
  const double fixed = aids.extraWork.farPairs ? cfg.skin : std::min(cfg.skin, aids.nearSkin);
  const double widest = std::min(cfg.skin, kNearSkin);
  if (aids.extraWork.farPairs || aids.nearSkin > 0) nearSkin.reset(fixed, fixed);
  else nearSkin.reset(widest / NearSkinChooser::kNarrowing, widest);
  nearAge = -1;
  nearSeen2 = 0;
  std::fill(nearCounts.begin(), nearCounts.end(), NearSkinChooser::Counts{});
}

// The particles are put in spatial order at a list build forced every kReorderEvery steps
// (and whenever particles were added). A fixed schedule, not the builds the skin triggers:
// the force sums depend on the particle order, so a schedule that did not depend on the skin
// (or on forced rebuilds) keeps the trajectory independent of both, bit for bit.
bool Simulation::Impl::reorderDue(int64_t step) { return step % kReorderEvery == 0; }

bool Simulation::Impl::reorderParticles() {
  double rmax = 0;
  for (double a : p.radius) rmax = std::max(rmax, a);
  // Cells one grain wide: the order must not depend on the skin (see reorderDue).
  const std::vector<int32_t> perm = spatialOrder(p.pos, p.immobile, 2 * rmax);
  const int n = static_cast<int>(perm.size());
  bool inOrder = !aids.renumberInOrder;
  for (int k = 0; k < n && inOrder; ++k) inOrder = perm[k] == k;
  if (!inOrder) {
    newIndex_.resize(n);
    for (int k = 0; k < n; ++k) newIndex_[perm[k]] = k;
    CacheLineVector<Vec3> sv;
    CacheLineVector<double> sd;
    CacheLineVector<uint8_t> su;
    CacheLineVector<int64_t> si;
    std::vector<int32_t> s32;
    for (auto* v : {&p.pos, &p.vel, &p.omega, &p.force, &p.torque, &side.springs, &floor.springs, &list.buildPos})
      permute(*v, perm, sv);
    for (auto* v : {&p.radius, &p.invMass, &p.invInertia, &p.mass, &side.fz, &floor.fz}) permute(*v, perm, sd);
    permute(p.immobile, perm, su);
    permute(p.id, perm, si);
    permute(order, perm, s32);
    for (int k = 0; k < n; ++k) slotOf[order[k]] = k;
  }
  // In order or renumbered, the mobile grains come first (a new scene may be in order).
  nMobile = 0;
  for (int k = 0; k < n; ++k) nMobile += p.immobile[k] ? 0 : 1;
  return !inOrder;
}

void Simulation::Impl::findWallCandidates() {
  const int n = static_cast<int>(p.size());
  const double R = side.radius, skin = cfg.skin;
  wallCand.clear();
  std::fill(wallFlags.begin(), wallFlags.end(), 0);
  for (int k = 0; k < n; ++k) {
    uint8_t near = 0;
    if (!p.immobile[k]) {
      const Vec3 r = list.buildPos[k];
      const double a = p.radius[k];
      if (side.present() && std::sqrt(r.x * r.x + r.y * r.y) + a > R - skin) near |= kNearSide;
      if (floor.present() && r.z - floor.z - a < skin) near |= kNearFloor;
    }
    // A grain too far from a wall at the build to touch it before the next build (it moves
    // less than half the skin) is not touching it now either: its spring is cleared here, as
    // its wall test would clear it this step.
    if (!(near & kNearSide)) {
      side.fz[k] = 0;
      if (wallFriction) side.springs[k] = {};
    }
    if (!(near & kNearFloor)) {
      floor.fz[k] = 0;
      if (wallFriction) floor.springs[k] = {};
    }
    wallFlags[k] = near;
    if (near) wallCand.push_back(k);
  }
  for (int b = 0; b <= ForceBlocks::kBlocks; ++b)
    candStart[b] = static_cast<int32_t>(std::lower_bound(wallCand.begin(), wallCand.end(), blocks.blockStart[b]) -
                                        wallCand.begin());
}

// Rebuilds the list from the current positions (`fromNow`), or, when only the order changes,
// from the positions of the last build: the same pairs, renumbered, so that the builds the
// skin triggers stay where they were.
void Simulation::Impl::rebuild(bool reorder, bool fromNow) {
  const size_t n = p.size();
  // On the team the steps run on now, not on every allowed thread: beside a busy process a
  // parallel region of more threads waits out a time slice at its barrier, and with a build
  // every 1,000 steps that cost one thread up to a tenth of its time. The list does not
  // depend on the thread count.
  const int threads = std::min(cfg.threads, team);
  const bool renumbered = reorder && reorderParticles();
  if (reorder) ++(renumbered ? times.renumberings : times.renumberingsInOrder);
  // A renumbering that found the grains in order (a packing at rest, a slow wall) would build
  // the same list from the same positions, the same blocks and the same wall candidates: the
  // steps go on with what they have, the near entries and hot grains too, and the forces are
  // the same bits (a test compares it with the renumbering done anyway).
  if (reorder && !renumbered && !fromNow && !listDirty && list.buildPos.size() == n) return;
  // The springs to carry, in the new numbering, for a list built by search (the list's rows
  // are still in the old one); a renumbered list maps its own.
  auto seeds = [&] { list.seedsRenumbered(renumbered ? &newIndex_ : nullptr, static_cast<int>(n), seeds_); };
  if (fromNow || list.buildPos.size() != n) {
    seeds();
    list.build(p.pos, p, cfg.skin, threads, &seeds_);
  } else if (renumbered) {
    list.renumber(newIndex_);  // the pairs of the last build, in the new order
  } else {
    seeds();
    const int64_t builds = list.builds;
    list.build(list.buildPos, p, cfg.skin, threads, &seeds_);
    list.builds = builds;  // a renumbering, not a build
  }
  blocks.build(list, static_cast<int>(n), pairFriction);
  near.resize(list.entries(), n, pairFriction);
  hot.reset(n, ForceBlocks::kBlocks);
  findWallCandidates();
  placeThreadBoundaryOnLines();
  listDirty = false;
  pubStale = true;
}

// The start of the middle block, where two threads (and the middle two of four) meet, begins a
// cache line in every per-grain array the steps touch (cache_line_vector.h). The block starts
// are fixed by the particle count alone (the force sums' order depends on them), so it is the
// arrays that move. On the 2-core VM with the cores far apart, two threads at 3,077 grains ran
// at 1.63x one thread with every array starting on a line (each one's line at grain 1,538 then
// held grains of both threads), and at 1.74x with this placement against 1.72x with glibc's
// (medians of 12 alternated rounds; the block starts cut on lines gave 1.77x, but changed the
// bits).
void Simulation::Impl::placeThreadBoundaryOnLines() {
  const size_t k = static_cast<size_t>(blocks.blockStart[ForceBlocks::kBlocks / 2]);
  for (auto* v : {&p.pos, &p.vel, &p.omega, &p.force, &p.torque, &side.springs, &floor.springs, &near.builtAt,
                  &hot.at, &list.buildPos})
    putOnLine(*v, k);
  for (auto* v : {&p.radius, &p.invMass, &p.invInertia, &p.mass, &side.fz, &floor.fz}) putOnLine(*v, k);
  putOnLine(p.immobile, k);
  putOnLine(hot.flag, k);
  putOnLine(near.end, k);
}

template <NormalLaw L, bool PF, bool WF, bool Update>
inline void Simulation::Impl::wallContacts(int i, uint8_t near, double vWall, Vec3& F, Vec3& T,
                                           ContactRecord* rec, int* nrec) {
  const Vec3 r = p.pos[i], v = p.vel[i], w = p.omega[i];
  const double a = p.radius[i];
  const double m = p.mass[i];
  // Only a real step records the wall forces for observe(); an evaluation (contacts()) reads.
  if constexpr (Update) side.fz[i] = 0;
  const double R = side.radius;
  if (side.present() && (near & kNearSide)) {
    const double rho2 = r.x * r.x + r.y * r.y;
    if (touchesSideWall(rho2, a, R)) {
      const SideWallGeometry gw = sideWallGeometry(r.x, r.y, rho2, v, w, a, R, vWall);
      const Vec3 n = gw.n;
      const double rho = gw.rho;
      Vec3 scratch{};
      Vec3& s = WF ? side.springs[i] : scratch;
      const ContactResult c = contactForce<L, WF, Update>(gw.delta, n, gw.vrel, m, cfg.contact.mu_wall, lc, s);
      F += c.force;
      if constexpr (WF) T -= a * c.nxFt;
      if constexpr (Update) side.fz[i] = c.force.z;
      // The branch runs from the contact point on the wall to the centre, as the floor's does.
      if (rec) rec[(*nrec)++] = {ContactKind::SideWall, i, -1, (R - rho) * n, c.force, c.fn, c.ft, gw.delta};
    } else if constexpr (WF && Update) {
      side.springs[i] = {};
    }
  }
  floorContact<L, WF, Update>(i, near, F, T, rec, nrec);
}

template <NormalLaw L, bool WF, bool Update>
inline void Simulation::Impl::floorContact(int i, uint8_t near, Vec3& F, Vec3& T, ContactRecord* rec,
                                           int* nrec) {
  if constexpr (Update) floor.fz[i] = 0;
  if (floor.present() && (near & kNearFloor)) {
    const Vec3 r = p.pos[i], v = p.vel[i], w = p.omega[i];
    const double a = p.radius[i];
    const double m = p.mass[i];
    const double h = r.z - floor.z;
    if (h < a) {
      const Vec3 n{0, 0, 1};
      const Vec3 vrel = v - a * cross(w, n);
      Vec3 scratch{};
      Vec3& s = WF ? floor.springs[i] : scratch;
      const ContactResult c = contactForce<L, WF, Update>(a - h, n, vrel, m, cfg.contact.mu_wall, lc, s);
      F += c.force;
      if constexpr (WF) T -= a * c.nxFt;
      if constexpr (Update) floor.fz[i] = c.force.z;
      if (rec) rec[(*nrec)++] = {ContactKind::Floor, i, -1, h * n, c.force, c.fn, c.ft, a - h};
    } else if constexpr (WF && Update) {
      floor.springs[i] = {};
    }
  }
}

// Velocity-Verlet steps (the integration LAMMPS's fix nve/sphere does), one OpenMP region for
// as many steps as run without a list build. Each thread owns the particles of its blocks
// (force_blocks.h) for the whole region:
//   1. half kick + drift of its mobile grains, tracking the largest displacement since the
//      near build; barrier;
//   2. when a grain moved half the second skin, or the list was just built: the list's own
//      moves are checked (one more barrier), and when they could reach half the skin before
//      the next check the region is left to rebuild the list; else each thread rebuilds the
//      near entries of its blocks (near_list.h);
//   3. pair forces of its blocks over their near entries (Newton's third law inside a block,
//      the cross buffer across), then its flag raised;
//   4. wall forces of its wall candidates; a wait for the flags of the earlier threads alone;
//      the cross-buffer gather and the second half kick, in the same pass as step 1 of the
//      next step (unless the region ends there).
// Step 4 needs the pair forces of earlier threads only: a grain's cross slots are written by
// grains of lower index (a half list), and its kick and drift must wait for the earlier
// threads that read its position, velocity and spin, for the same reason. Later threads
// neither write what it reads nor read what it writes until the next barrier. So the first
// thread never waits at step 4: when an earlier thread's pair forces take longer, the later
// threads' walls overlap them; when a later thread's do, the earlier threads' walls, kicks and
// next drifts do.
// Step 4 touches only the thread's own grains and step 1 of the next step too, so no barrier
// is needed between them: one barrier a step, two when the near entries are rebuilt. No
// atomic read-modify-writes, and every sum runs in an order fixed by the blocks and the list,
// so the result is bit-identical for any thread count.
template <NormalLaw L, bool PF, bool WF, bool RotAlways, bool U>
Simulation::Impl::RunResult Simulation::Impl::runSteps(Impl& s, int64_t maxSteps, bool startAtForces) {
  constexpr bool Rot = PF || WF || RotAlways;  // without friction no torque can arise
  EngineParticles& p = s.p;
  const int T = std::min(s.team, ForceBlocks::kBlocks);
  const int nMob = s.nMobile;
  const double dt = s.cfg.dt, half = 0.5 * dt;
  // Each step checks only the moves since the near build, against half the second skin (less
  // a hair, so that the bound on how close a left-out pair can come holds with the rounding
  // of the distances). The list's own moves are checked at near builds only: a list that
  // holds there for moves of half the skin less half the second skin holds until the next.
  // The second skin changes only at near builds, before that check.
  const double listSkin = s.cfg.skin;
  auto moveBounds = [listSkin](double skin, double& nearHalf2, double& listHalf2) {
    nearHalf2 = 0.25 * (1 - 1e-9) * skin * skin;
    const double listSlack = 0.5 * (listSkin - skin);
    listHalf2 = (1 - 1e-9) * listSlack * listSlack;
  };
  const bool forced = s.aids.rebuildEveryStep;
  const int laneChunk = s.aids.laneChunk > 0 ? std::min(s.aids.laneChunk, kLaneChunk) : kLaneChunk;
  const Vec3 g = s.cfg.gravity;
  const double mu = s.cfg.contact.mu;
  const LawConstants lc = s.lc;
  // Raw restrict pointers: the stores below cannot then alias the particle arrays, so the
  // compiler keeps array bases and per-particle values in registers across the inner loops.
  const int32_t* __restrict revOff = s.blocks.revOffsets.data();
  const int32_t* __restrict revSlots = s.blocks.revSlots.data();
  // Not restrict: the pair forces write the cross slots through the kernel's data.
  const Vec3* crossF = s.blocks.crossF.data();
  const Vec3* crossT = PF ? s.blocks.crossT.data() : nullptr;
  Vec3* __restrict pos = p.pos.data();
  Vec3* __restrict vel = p.vel.data();
  Vec3* __restrict omega = p.omega.data();
  Vec3* __restrict force = p.force.data();
  Vec3* __restrict torque = p.torque.data();
  const Vec3* __restrict buildPos = s.list.buildPos.data();
  // Not restrict: the near build writes these positions through the kernel's data.
  const Vec3* nearBuiltAt = s.near.builtAt.data();
  const int32_t* __restrict cand = s.wallCand.data();
  const uint8_t* __restrict wallFlags = s.wallFlags.data();
  // Slots 0 and 1: the largest squared move since the near build, at even and odd steps (a
  // thread that needs no one at step 4 can write the next step's before a slower one has read
  // this step's; the barrier keeps it within one step); kListMoveSlot: since the list build,
  // at near builds; kHotSlot and the next: the hot grains' largest squared move since the list
  // build, at even and odd steps.
  constexpr int kListMoveSlot = 2, kHotSlot = 3;
  s.threadMax.reserve(T, kHotSlot + 2);
  auto moveMaxima = [&s](int q) { return s.threadMax.region(q); };
  const GrainProperties gp{p.radius.data(), p.invMass.data(), p.invInertia.data(), p.mass.data(), nMob,
                           s.uRadius,       s.uMass,          s.uInvMass,          s.uInvInertia};
  const PairKernelData kd{s.list.offsets.data(), s.list.partner.data(), PF ? s.list.shear.data() : nullptr,
                          s.blocks.crossBegin.data(), s.blocks.crossSlot.data(), s.blocks.crossF.data(),
                          PF ? s.blocks.crossT.data() : nullptr, pos, vel, omega, force, torque,
                          s.near.slots.data(), PF ? s.near.springs.data() : nullptr,
                          s.near.end.data(), s.near.builtAt.data(), s.hot.flag.data(), s.hot.at.data(),
                          laneChunk, gp, g, mu, lc};
  const SideWallKernelData wd{cand,         wallFlags,     pos,    vel,  omega, p.radius.data(),
                              p.mass.data(), force,         torque, WF ? s.side.springs.data() : nullptr,
                              s.side.fz.data(), s.side.present(), kNearSide, s.side.radius,
                              s.cfg.contact.mu_wall, laneChunk, lc};
  // Per thread, the own sums of a block's grains (pair_kernel.h), zero between blocks.
  int maxBlock = 0;
  for (int b = 0; b < ForceBlocks::kBlocks; ++b)
    maxBlock = std::max(maxBlock, s.blocks.blockStart[b + 1] - s.blocks.blockStart[b]);
  s.ownSums.reserve(T, 2 * static_cast<size_t>(maxBlock));
  auto pairBlock = [&kd, &s, maxBlock](int tid, int b0, int b1, bool toOtherThread) {
    Vec3* own = s.ownSums.region(tid);
    pairForces<L, PF, Rot, U>(kd, b0, b1, own, own + maxBlock, toOtherThread);
  };
  auto nearBlock = [&kd](int b0, int b1, double skin, NearSkinChooser::Counts& counts) {
    buildNearEntries<PF, U>(kd, b0, b1, skin, counts);
  };
  auto writeBackSprings = [&kd](int b0, int b1) { writeBackNearSprings<PF>(kd, b0, b1); };
  NearSkinChooser::Counts* nearCounts = s.nearCounts.data();

  // What the threads read from the engine at the start and what the first one hands back at
  // the end, in copies of their own: the first thread, which waits for no one after its pair
  // forces, could otherwise write the end of a short region while another still reads its
  // start.
  struct RegionState {
    double time;
    int64_t steps;
    bool nearDirty;
    NearSkinChooser nearSkin;
    int64_t nearAge;
    double nearSeen2;
  };
  const RegionState in{s.time, s.steps, s.near.dirty, s.nearSkin, s.nearAge, s.nearSeen2};
  RegionState out = in;
  RunResult result;
  auto body = [&](int tid) {
    int r0, r1;
    s.blocks.range(tid, T, r0, r1);
    const int m0 = std::min(r0, nMob), m1 = std::min(r1, nMob);
    const int bFirst = tid * ForceBlocks::kBlocks / T, bLast = (tid + 1) * ForceBlocks::kBlocks / T;
    // Every thread keeps the same clock and counter (the same operations on the same values).
    double t = in.time;
    int64_t stepsDone = in.steps;
    StageClock sc(s.timing);
    StageTimings& myTimes = *s.threadTimes.region(tid);
    // The team's barrier, of flags (step_flags.h): each thread's n-th of the region. The time
    // before it goes to `stage`, the wait to the barrier's own.
    int64_t barriers = 0;
    auto sync = [T, tid, &s, &barriers, &sc, &myTimes](double& stage) {
      if (T > 1) {
        sc.lap(stage);
        s.arrived.raise(tid, ++barriers);
        s.arrived.waitForAll(T, barriers);
        sc.lap(myTimes.barrierWait);
      }
    };
    bool atForces = startAtForces;
    bool nearDue = in.nearDirty;
    // Every thread makes the same choices of the second skin from the same numbers, each on
    // its own copies (a thread still testing the moves must not see another's new bounds).
    NearSkinChooser chooser = in.nearSkin;
    double nearHalf2, listHalf2;
    moveBounds(chooser.skin(), nearHalf2, listHalf2);
    bool nearValid = !in.nearDirty;
    int64_t nearAge = in.nearAge;
    double nearSeen2 = in.nearSeen2;
    int64_t k = 0;
    bool rebuild = false, moved = false;
    // The half kick and drift of a step, and the largest squared move since the near build.
    auto halfKickAndDrift = [&](int i, Vec3 F, Vec3 Tq, double& mdNear) {
      vel[i] += (half * gp.invMassOf<U>(i)) * F;
      pos[i] += dt * vel[i];
      if constexpr (Rot) omega[i] += (half * gp.invInertiaOf<U>(i)) * Tq;
      mdNear = std::max(mdNear, norm2(pos[i] - nearBuiltAt[i]));
    };
    // Wall forces done, the cross buffer's reactions are gathered and the second half kick
    // given; with Drift, the next step's half kick and drift follow in the same pass (the
    // same operations on the same values as a pass of their own, so the same bits).
    double mdNear = 0;
    auto gatherAndKick = [&](auto driftTag) {
      constexpr bool Drift = decltype(driftTag)::value;
      // Restrict here: while a thread gathers, no one writes the slots it reads (later threads
      // write only their own blocks' slots), so the compiler may keep them apart from the stores.
      const Vec3* __restrict gatherF = crossF;
      const Vec3* __restrict gatherT = crossT;
      // The base grains' forces move nothing; only the observers read them, after the region.
      // They are gathered at its last step only (from the same slots, in the same order): at
      // every step the thread holding the base would read the lines the bottom layer's thread
      // has just written, a cache miss each from the other core.
      const int gatherEnd = Drift ? m1 : r1;
      for (int i = r0; i < gatherEnd; ++i) {
        Vec3 F = force[i], Tq{};
        if constexpr (Rot) Tq = torque[i];
        const double ai = gp.radiusOf<U>(i);
        for (int q = revOff[i]; q < revOff[i + 1]; ++q) {
          const int slot = revSlots[q];
          F -= gatherF[slot];
          if constexpr (PF) Tq -= ai * gatherT[slot];
        }
        if (i < nMob) {
          vel[i] += (half * gp.invMassOf<U>(i)) * F;
          if constexpr (Rot) omega[i] += (half * gp.invInertiaOf<U>(i)) * Tq;
          if constexpr (Drift) halfKickAndDrift(i, F, Tq, mdNear);
        }
        // With the next step's drift done here, no one reads the step's forces: the next pair
        // forces start them afresh, and a region never ends after a drift without its forces
        // (a list build stops it there, and the next region starts at the forces).
        if constexpr (!Drift) {
          force[i] = F;
          if constexpr (Rot) torque[i] = Tq;
        }
      }
    };
    bool drifted = false;  // this step's half kick and drift were done with the last kick
    for (;;) {
      if (!atForces) {
        if (k == maxSteps) break;
        if (!drifted) {
          mdNear = 0;
          for (int i = m0; i < m1; ++i) halfKickAndDrift(i, force[i], Rot ? torque[i] : Vec3{}, mdNear);
        }
        const int parity = static_cast<int>(stepsDone & 1);
        moveMaxima(tid)[parity] = mdNear;
        // The hot grains, against the list's bound: their moves are not in mdNear (NaN).
        double hotMove2 = 0;
        for (int b = bFirst; b < bLast; ++b)
          hotMove2 = std::max(hotMove2, s.hot.maxMove2(b, s.blocks.blockStart[b], pos, buildPos));
        moveMaxima(tid)[kHotSlot + parity] = hotMove2;
        t += dt;
        ++stepsDone;
        sync(myTimes.drift);
        double maxNear2 = 0;
        bool hotFar = false;
        for (int q = 0; q < T; ++q) {
          maxNear2 = std::max(maxNear2, moveMaxima(q)[parity]);
          hotFar = hotFar || moveMaxima(q)[kHotSlot + parity] > listHalf2;
        }
        // A hot grain past the list's bound: the near build checks the list first.
        nearDue = nearDue || maxNear2 > nearHalf2 || hotFar;
        if (nearValid) {
          ++nearAge;
          nearSeen2 = maxNear2;
        } else {
          nearAge = -1;  // moves against positions of another numbering, or none
        }
        sc.lap(myTimes.drift);
        if (forced || reorderDue(stepsDone)) { rebuild = true; moved = forced; break; }
      }
      if (nearDue) {
        // The list must hold until the next near build: the list's own moves are checked
        // here, also right after a renumbering (which keeps the last build's pairs).
        double md = 0;
        for (int i = m0; i < m1; ++i) md = std::max(md, norm2(pos[i] - buildPos[i]));
        // Its own slot: a thread still reading the near maxima must not see this.
        moveMaxima(tid)[kListMoveSlot] = md;
        // The hot grains of the entries built now, from the moves since the last build, which
        // this build's checks allowed (read by every block's build: before the barrier).
        for (int b = bFirst; b < bLast; ++b)
          s.hot.choose(b, s.blocks.blockStart[b], std::min(s.blocks.blockStart[b + 1], nMob), pos, nearBuiltAt,
                       nearHalf2, nearValid && !s.aids.noHotGrains);
        // The second skin of the entries built now, from the last build's counts (read before
        // the barrier, written after it). Every slot: the last build may have run on a larger
        // team (the slots it did not use are zero).
        if (nearAge > 0) {
          NearSkinChooser::Counts last;
          for (size_t q = 0; q < s.nearCounts.size(); ++q) last += nearCounts[q];
          moveBounds(chooser.choose(last, nearSeen2, nearAge), nearHalf2, listHalf2);
          nearAge = -1;  // chosen: a list build in between does not choose again
        }
        sync(myTimes.drift);
        moved = false;
        for (int q = 0; q < T; ++q) moved = moved || moveMaxima(q)[kListMoveSlot] > listHalf2;
        sc.lap(myTimes.drift);
        if (moved) { rebuild = true; break; }
        // Each thread its own grains: no barrier, since the forces of a grain read only its
        // own near entries (and the positions, made current by the drift's barrier, or by the
        // region's start). The cross slots cleared here reach the later threads' gathers
        // through this thread's flag, like those its pair forces write.
        NearSkinChooser::Counts mine;
        for (int b = bFirst; b < bLast; ++b) {
          if (nearValid) writeBackSprings(s.blocks.blockStart[b], s.blocks.blockStart[b + 1]);
          nearBlock(s.blocks.blockStart[b], s.blocks.blockStart[b + 1], chooser.skin(), mine);
        }
        nearCounts[tid] = mine;
        if (tid == 0)
          for (size_t q = T; q < s.nearCounts.size(); ++q) nearCounts[q] = {};
        nearValid = true;
        nearAge = 0;
        nearSeen2 = 0;
        nearDue = false;
        if (tid == 0) {
          ++s.times.nearBuilds;
          // Every block's count is in: written before the barrier, and again only at the next build.
          for (int b = 0; b < ForceBlocks::kBlocks; ++b) s.times.hotGrains += s.hot.count[b];
        }
        sc.lap(myTimes.nearBuild);
      }
      atForces = false;
      const double vWall = s.program.velocity(t - s.programStart);
      // The cross slots of a thread's last block belong to the next thread's grains.
      const bool beforeAnother = tid + 1 < T;
      for (int b = bFirst; b < bLast; ++b)
        pairBlock(tid, s.blocks.blockStart[b], s.blocks.blockStart[b + 1], beforeAnother && b + 1 == bLast);
      if (beforeAnother) finishCrossStores();
      const int64_t step = k + 1;  // this step's number in the region, from 1
      s.pairDone.raise(tid, step);
      sc.lap(myTimes.pairForces);
      // Block by block, so that a candidate's lane does not depend on the team.
      for (int b = bFirst; b < bLast; ++b)
        sideWallForces<L, WF, Rot>(wd, s.candStart[b], s.candStart[b + 1], vWall,
                                   [&s](int i, uint8_t flags, Vec3& F, Vec3& Tq) {
                                     s.floorContact<L, WF, true>(i, flags, F, Tq, nullptr, nullptr);
                                   });
      sc.lap(myTimes.walls);
      ++k;
      // The first thread waits for no one: its wait stays zero.
      if (tid > 0) {
        s.pairDone.waitForEarlier(tid, step);
        sc.lap(myTimes.flagWait);
      }
      // Not after the region's last step: the caller reads its velocities and forces.
      drifted = k < maxSteps;
      mdNear = 0;
      if (drifted) gatherAndKick(std::true_type{});
      else gatherAndKick(std::false_type{});
      sc.lap(myTimes.kick);
      if (s.timing) ++myTimes.steps;  // the steps this thread ran
    }
    // Outside the steps the list's springs are the springs (near_list.h).
    if (nearValid)
      for (int b = bFirst; b < bLast; ++b) writeBackSprings(s.blocks.blockStart[b], s.blocks.blockStart[b + 1]);
    if (tid == 0) {
      // Still due only if the region stopped before the forces (a list build follows, which
      // makes them due anyway) or ran no step.
      out = {t, stepsDone, nearDue, chooser, nearAge, nearSeen2};
      result = {k, rebuild, moved};
    }
  };
  s.pairDone.reset(T);
  s.arrived.reset(T);
  if (T > s.threadTimes.threads()) {
    // Growing clears the regions: what the threads have timed so far is kept.
    std::vector<StageTimings> kept;
    for (int q = 0; q < s.threadTimes.threads(); ++q) kept.push_back(*s.threadTimes.region(q));
    s.threadTimes.reserve(T, 1);
    for (size_t q = 0; q < kept.size(); ++q) *s.threadTimes.region(static_cast<int>(q)) = kept[q];
  }
  if (T <= 1) {
    body(0);
  } else {
#pragma omp parallel num_threads(T)
    body(omp_get_thread_num());
  }
  s.time = out.time;
  s.steps = out.steps;
  s.near.dirty = out.nearDirty;
  s.nearSkin = out.nearSkin;
  s.nearAge = out.nearAge;
  s.nearSeen2 = out.nearSeen2;
  return result;
}

double Simulation::Impl::maxOverlap() const {
  double m = 0;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    for (int e = list.offsets[i]; e < list.offsets[i + 1]; ++e) {
      const int j = list.partner[e];
      m = std::max(m, p.radius[i] + p.radius[j] - norm(p.pos[i] - p.pos[j]));
    }
    if (p.immobile[i]) continue;
    if (cfg.cylinderRadius > 0)
      m = std::max(m, std::hypot(p.pos[i].x, p.pos[i].y) + p.radius[i] - cfg.cylinderRadius);
    if (cfg.hasFloor) m = std::max(m, p.radius[i] - (p.pos[i].z - cfg.floorZ));
  }
  return m;
}

bool Simulation::Impl::check(NumericalError* err) const {
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    const Vec3 r = p.pos[i], v = p.vel[i], w = p.omega[i];
    const double sum = r.x + r.y + r.z + v.x + v.y + v.z + w.x + w.y + w.z;
    if (!std::isfinite(sum)) {
      if (err) *err = {std::isfinite(r.x + r.y + r.z) ? "non-finite velocity" : "non-finite position",
                       steps, p.id[i], sum, 0};
      return false;
    }
    // Energy blowing up shows first as a grain far faster than anything gravity, the pour or
    // the wall can give it (a few d/tau here).
    const double v2 = norm2(v);
    if (v2 > maxSpeedAllowed * maxSpeedAllowed) {
      if (err) *err = {"speed (d/tau)", steps, p.id[i], std::sqrt(v2), maxSpeedAllowed};
      return false;
    }
  }
  // Locate the worst overlap only when the bound is broken: the scan above is the cheap part.
  const double m = maxOverlap();
  if (m > maxOverlapAllowed) {
    int64_t who = -1;
    for (int i = 0; i < n && who < 0; ++i)
      for (int e = list.offsets[i]; e < list.offsets[i + 1]; ++e) {
        const int j = list.partner[e];
        if (p.radius[i] + p.radius[j] - norm(p.pos[i] - p.pos[j]) >= m) { who = p.id[i]; break; }
      }
    if (err) *err = {"overlap (d)", steps, who, m, maxOverlapAllowed};
    return false;
  }
  return true;
}

const ParticleArrays& Simulation::Impl::outside() const {
  if (!pubStale) return pub;
  auto out = [&](const auto& in, auto& to) { scatterBy(in, order, to); };
  out(p.pos, pub.pos); out(p.vel, pub.vel); out(p.omega, pub.omega); out(p.force, pub.force);
  out(p.torque, pub.torque); out(p.radius, pub.radius); out(p.invMass, pub.invMass);
  out(p.invInertia, pub.invInertia); out(p.immobile, pub.immobile); out(p.mass, pub.mass);
  out(p.id, pub.id);
  pubStale = false;
  return pub;
}

Simulation::Simulation(const SceneConfig& config, const EngineAids& aids) : impl_(std::make_unique<Impl>()) {
  if (!(config.dt > 0)) throw std::invalid_argument("SceneConfig.dt must be > 0");
  if (config.skin < 0) throw std::invalid_argument("SceneConfig.skin must be >= 0");
  if (config.threads < 1) throw std::invalid_argument("SceneConfig.threads must be >= 1");
  impl_->cfg = config;
  impl_->aids = aids;
  impl_->nearCounts.assign(config.threads, {});
  impl_->teams.setFreeCores(&freeCoresNow);
  impl_->teams.reset(config.threads, true);
  impl_->configure();
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

size_t Simulation::addParticle(Vec3 pos, double radius, double mass, bool immobile, Vec3 vel,
                               Vec3 omega) {
  if (!(radius > 0) || !(mass > 0)) throw std::invalid_argument("particle radius and mass must be > 0");
  Impl& s = *impl_;
  EngineParticles& p = s.p;
  const int32_t index = static_cast<int32_t>(p.size());
  p.pos.push_back(pos);
  p.vel.push_back(immobile ? Vec3{} : vel);
  p.omega.push_back(immobile ? Vec3{} : omega);
  p.force.push_back(immobile ? Vec3{} : mass * s.cfg.gravity);
  p.torque.push_back({});
  p.radius.push_back(radius);
  p.mass.push_back(mass);
  p.invMass.push_back(immobile ? 0.0 : 1.0 / mass);
  p.invInertia.push_back(immobile ? 0.0 : 1.0 / (0.4 * mass * radius * radius));
  p.immobile.push_back(immobile ? 1 : 0);
  p.id.push_back(index);
  s.order.push_back(index);
  s.slotOf.push_back(index);
  s.ensureSizes();
  s.listDirty = true;
  s.pubStale = true;
  return index;
}

void Simulation::setWallProgram(const WallProgram& program) {
  impl_->program = program;
  impl_->programStart = impl_->time;
}

bool Simulation::step(int64_t n, NumericalError* error) {
  Impl& s = *impl_;
  if (s.list.buildPos.size() != s.p.size()) s.listDirty = true;
  if (s.listDirty) {
    s.classify();
    s.rebuild(true, true);
  }
  constexpr int64_t kCheckEvery = 200;
  constexpr int64_t kTrialSlice = 2;  // steps: a wrong team's slice costs a few time slices
  s.pubStale = true;
  int64_t k = 0;
  while (k < n) {
    const int64_t chunk = std::min(n - k, kCheckEvery - s.steps % kCheckEvery);
    // The chunk in parts: a probe of the other team size (see TeamChooser) runs first.
    for (int64_t done = 0; done < chunk;) {
      int64_t part = chunk - done;
      s.team = s.teams.next(&part);
      // Steps on trial run a few at a time, to stop them once they have lost (TeamChooser):
      // slices of kTrialSlice steps, doubling while the trial holds, so that a slow team is
      // caught after its first slice and a fast one is not timed through many regions.
      const double cutoff = s.teams.cutoff();
      int64_t slice = std::isfinite(cutoff) ? kTrialSlice : part;
      double stepping = 0;
      bool atForces = false, cut = false;
      int64_t partDone = 0;
      while (partDone < part) {
        const auto t0 = std::chrono::steady_clock::now();
        const Impl::RunResult r = s.runFn(s, std::min(part - partDone, slice), atForces);
        stepping += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        partDone += r.completed;
        atForces = r.needRebuild;
        if (r.needRebuild) {
          StageClock sc(s.timing);
          s.rebuild(Impl::reorderDue(s.steps), r.moved);
          sc.lap(s.times.rebuild);
          ++s.times.rebuilds;
        } else if (stepping > cutoff && partDone < part) {
          cut = true;  // between two whole steps: the rest of the chunk goes on another team
          break;
        } else {
          slice *= 2;
        }
      }
      if (cut) s.teams.abandon();
      else s.teams.record(s.team, part, stepping);
      done += partDone;
    }
    k += chunk;
    if (s.timing) s.times.steps += chunk;
    if (s.steps % kCheckEvery == 0 || k == n) {
      StageClock sc(s.timing);
      const bool ok = s.check(error);
      sc.lap(s.times.checks);
      if (!ok) return false;
    }
  }
  return true;
}

const ParticleArrays& Simulation::particles() const { return impl_->outside(); }
const SceneConfig& Simulation::config() const { return impl_->cfg; }
double Simulation::time() const { return impl_->time; }
int64_t Simulation::stepCount() const { return impl_->steps; }
int64_t Simulation::rebuildCount() const { return impl_->list.builds; }
int64_t Simulation::neighborEntries() const { return static_cast<int64_t>(impl_->list.entries()); }
int64_t Simulation::nearEntries() const {
  const Impl& s = *impl_;
  if (s.near.dirty) return 0;
  int64_t n = 0;
  for (int b = 0; b < ForceBlocks::kBlocks; ++b) {
    const int b0 = s.blocks.blockStart[b], b1 = s.blocks.blockStart[b + 1];
    if (b0 < b1) n += s.near.end[b1 - 1] - s.list.offsets[b0];
  }
  return n;
}
void Simulation::setMaxOverlapAllowed(double d) { impl_->maxOverlapAllowed = d; }
void Simulation::setMaxSpeedAllowed(double v) { impl_->maxSpeedAllowed = v; }
void Simulation::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  impl_->cfg.threads = threads;
  impl_->nearCounts.assign(threads, {});
  impl_->teams.reset(threads, impl_->adaptiveTeam);
}
void Simulation::setAdaptiveThreads(bool on) {
  impl_->adaptiveTeam = on;
  impl_->teams.reset(impl_->cfg.threads, on);
}
int Simulation::activeThreads() const { return impl_->teams.active(); }
void Simulation::setStageTiming(bool on) {
  impl_->timing = on;
  impl_->times = {};
  impl_->threadTimes.reserve(std::min(std::max(1, impl_->cfg.threads), ForceBlocks::kBlocks), 1);
  for (int t = 0; t < impl_->threadTimes.threads(); ++t) *impl_->threadTimes.region(t) = {};
}
StageTimings Simulation::stageTimings() const {
  StageTimings t = impl_->times;
  if (impl_->threadTimes.threads() > 0) {
    const StageTimings& first = *impl_->threadTimes.region(0);
    t.drift = first.drift;
    t.nearBuild = first.nearBuild;
    t.pairForces = first.pairForces;
    t.walls = first.walls;
    t.kick = first.kick;
    t.barrierWait = first.barrierWait;
    t.flagWait = first.flagWait;
  }
  t.nearSkin = impl_->nearSkin.skin();
  return t;
}
std::vector<StageTimings> Simulation::threadStageTimings() const {
  // A team has at most one thread a force block (runSteps).
  const int n = std::min({std::max(1, impl_->cfg.threads), ForceBlocks::kBlocks, impl_->threadTimes.threads()});
  std::vector<StageTimings> v;
  for (int t = 0; t < n; ++t) v.push_back(*impl_->threadTimes.region(t));
  return v;
}

size_t Simulation::memoryBytes() const {
  const Impl& s = *impl_;
  auto vb = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  auto arraysBytes = [&vb](const auto& a) {
    return vb(a.pos) + vb(a.vel) + vb(a.omega) + vb(a.force) + vb(a.torque) + vb(a.radius) + vb(a.invMass) +
           vb(a.invInertia) + vb(a.immobile) + vb(a.mass) + vb(a.id);
  };
  size_t b = arraysBytes(s.p) + arraysBytes(s.pub);
  b += vb(s.order) + vb(s.slotOf) + vb(s.side.springs) + vb(s.floor.springs) + vb(s.side.fz) +
       vb(s.floor.fz) + vb(s.wallCand) + vb(s.wallFlags) + vb(s.newIndex_) + vb(s.seeds_.offsets) +
       vb(s.seeds_.partner) + vb(s.seeds_.shear) + s.ownSums.bytes() + s.threadMax.bytes() + s.threadTimes.bytes() +
       s.pairDone.bytes() + s.arrived.bytes();
  return b + s.list.bytes() + s.blocks.bytes() + s.near.bytes() + s.hot.bytes();
}

Observables Simulation::observe() const {
  const Impl& s = *impl_;
  const EngineParticles& p = s.p;
  Observables o;
  o.time = s.time;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.immobile[i]) {
      o.baseLoad -= p.force[i].z;
      continue;
    }
    o.kineticTranslational += 0.5 * p.mass[i] * norm2(p.vel[i]);
    o.kineticRotational += 0.5 / p.invInertia[i] * norm2(p.omega[i]);
    o.baseLoad += s.floor.fz[i];
    o.sideWallLoad += s.side.fz[i];
    ++o.mobileCount;
    o.mobileMass += p.mass[i];
  }
  const double gmag = norm(s.cfg.gravity);
  if (gmag > 0) { o.baseLoad /= gmag; o.sideWallLoad /= gmag; }
  o.maxOverlap = s.list.buildPos.size() == p.size() ? s.maxOverlap() : 0;
  o.wallDisplacement = s.program.displacement(s.time - s.programStart);
  o.wallVelocity = s.wallVelocity();
  return o;
}

void Simulation::refreshForces() {
  // Loading the state builds the neighbour list, which a scene that has not stepped lacks.
  EngineState st = saveState();
  loadState(st);
  ParticleArrays& p = st.particles;
  for (size_t i = 0; i < p.size(); ++i) {
    p.force[i] = p.immobile[i] ? Vec3{} : p.mass[i] * impl_->cfg.gravity;
    p.torque[i] = {};
  }
  // The step's torques act at the lever a_i along -n from the centre of i (n towards i, from
  // its partner or the wall), for pairs and walls alike.
  for (const ContactRecord& c : contacts()) {
    auto add = [&p](int32_t k, Vec3 f, Vec3 lever) {
      if (p.immobile[k]) return;
      p.force[k] += f;
      p.torque[k] += cross(lever, f);
    };
    const Vec3 n = (1.0 / norm(c.branch)) * c.branch;
    add(c.i, c.force, -p.radius[c.i] * n);
    if (c.j >= 0) add(c.j, -1.0 * c.force, p.radius[c.j] * n);
  }
  loadState(st);
}

std::vector<ContactRecord> Simulation::contacts() const {
  // Evaluation only: with Update = false the wall kernel writes nothing, so the const_cast is
  // just to share the step's (non-const) kernel.
  Impl& s = const_cast<Impl&>(*impl_);
  std::vector<ContactRecord> out;
  if (s.list.buildPos.size() != s.p.size()) return out;
  const EngineParticles& p = s.p;
  const int n = static_cast<int>(p.size());
  const double vWall = s.wallVelocity();
  auto run = [&](auto lawTag, auto pfTag, auto wfTag) {
    constexpr NormalLaw L = decltype(lawTag)::value;
    constexpr bool PF = decltype(pfTag)::value, WF = decltype(wfTag)::value;
    for (int i = 0; i < n; ++i) {
      for (int e = s.list.offsets[i]; e < s.list.offsets[i + 1]; ++e) {
        const int j = s.list.partner[e];
        const Vec3 d = p.pos[i] - p.pos[j];
        const double r = norm(d), rs = p.radius[i] + p.radius[j];
        if (r >= rs) continue;
        const Vec3 nrm = r > 0 ? (1.0 / r) * d : Vec3{0, 0, 1};
        const Vec3 vrel = p.vel[i] - p.vel[j] - cross(p.radius[i] * p.omega[i] + p.radius[j] * p.omega[j], nrm);
        Vec3 sh = PF ? s.list.shear[e] : Vec3{};
        const ContactResult c = contactForce<L, PF, false>(rs - r, nrm, vrel, 1.0 / (p.invMass[i] + p.invMass[j]),
                                                           s.cfg.contact.mu, s.lc, sh);
        out.push_back({ContactKind::Pair, s.order[i], s.order[j], d, c.force, c.fn, c.ft, rs - r});
      }
      if (p.immobile[i]) continue;
      ContactRecord rec[2];
      int nrec = 0;
      Vec3 F{}, T{};
      s.wallContacts<L, PF, WF, false>(i, kNearSide | kNearFloor, vWall, F, T, rec, &nrec);
      for (int k = 0; k < nrec; ++k) {
        rec[k].i = s.order[i];
        out.push_back(rec[k]);
      }
    }
  };
  using H = std::integral_constant<NormalLaw, NormalLaw::Hooke>;
  using Z = std::integral_constant<NormalLaw, NormalLaw::Hertz>;
  using T = std::true_type;
  using F = std::false_type;
  const bool hz = s.cfg.contact.law == NormalLaw::Hertz;
  if (hz) {
    if (s.pairFriction) { if (s.wallFriction) run(Z{}, T{}, T{}); else run(Z{}, T{}, F{}); }
    else { if (s.wallFriction) run(Z{}, F{}, T{}); else run(Z{}, F{}, F{}); }
  } else {
    if (s.pairFriction) { if (s.wallFriction) run(H{}, T{}, T{}); else run(H{}, T{}, F{}); }
    else { if (s.wallFriction) run(H{}, F{}, T{}); else run(H{}, F{}, F{}); }
  }
  return out;
}

double Simulation::elasticEnergy() const {
  const Impl& s = *impl_;
  const ContactParams& c = s.cfg.contact;
  auto normalEnergy = [&](double delta) {
    if (delta <= 0) return 0.0;
    return c.law == NormalLaw::Hertz ? 0.4 * c.kn * std::pow(delta, 2.5) / std::sqrt(c.d_ref)
                                     : 0.5 * c.kn * delta * delta;
  };
  double e = 0;
  for (const ContactRecord& r : contacts()) e += normalEnergy(r.overlap);
  if (s.pairFriction && c.law == NormalLaw::Hooke)
    for (const Vec3& sh : s.list.shear) e += 0.5 * c.kt * norm2(sh);
  return e;
}

double Simulation::potentialEnergy() const {
  const EngineParticles& p = impl_->p;
  double e = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (!p.immobile[i]) e -= p.mass[i] * dot(impl_->cfg.gravity, p.pos[i]);
  return e;
}

EngineState Simulation::saveState() const {
  const Impl& s = *impl_;
  const size_t n = s.p.size();
  EngineState st;
  st.particles = s.outside();
  st.order = s.order;
  auto outsideOrder = [&](const auto& in) {
    std::vector<Vec3> to;
    scatterBy(in, s.order, to);
    return to;
  };
  st.time = s.time;
  st.programStart = s.programStart;
  st.program = s.program;
  st.stepCount = s.steps;
  st.buildPos = outsideOrder(s.list.buildPos);
  st.rebuildCount = s.list.builds;
  if (s.pairFriction && s.list.buildPos.size() == n) {
    for (size_t i = 0; i < n; ++i)
      for (int e = s.list.offsets[i]; e < s.list.offsets[i + 1]; ++e) {
        const Vec3 sh = s.list.shear[e];
        if (sh.x != 0 || sh.y != 0 || sh.z != 0) st.pairSprings.push_back({s.order[i], s.order[s.list.partner[e]], sh});
      }
  }
  st.sideWallSprings = outsideOrder(s.side.springs);
  st.floorSprings = outsideOrder(s.floor.springs);
  return st;
}

void Simulation::loadState(const EngineState& st) {
  Impl& s = *impl_;
  const size_t n = st.particles.size();
  const ParticleArrays& q = st.particles;
  for (auto sz : {q.vel.size(), q.omega.size(), q.force.size(), q.torque.size(), q.radius.size(),
                  q.invMass.size(), q.invInertia.size(), q.immobile.size(), q.mass.size(), q.id.size()})
    if (sz != n) throw std::invalid_argument("engine state: particle arrays differ in length");
  for (const EngineState::PairSpring& ps : st.pairSprings)
    if (ps.i < 0 || static_cast<size_t>(ps.i) >= n || ps.j < 0 || static_cast<size_t>(ps.j) >= n)
      throw std::invalid_argument("engine state: spring refers to a missing particle");
  // The saved internal order, if it is a permutation (else the insertion order). The step needs
  // the mobile grains first: an order without that is replaced by the spatial order.
  std::vector<int32_t> order(n);
  bool validPerm = st.order.size() == n;
  if (validPerm) {
    std::vector<uint8_t> seen(n, 0);
    for (int32_t o : st.order) {
      if (o < 0 || static_cast<size_t>(o) >= n || seen[o]) { validPerm = false; break; }
      seen[o] = 1;
    }
  }
  for (size_t k = 0; k < n; ++k) order[k] = validPerm ? st.order[k] : static_cast<int32_t>(k);
  size_t mobile = 0;
  for (size_t i = 0; i < n; ++i) mobile += q.immobile[i] ? 0 : 1;
  bool reorder = false;
  for (size_t k = 0; k < n; ++k)
    if ((k < mobile) != (q.immobile[order[k]] == 0)) { reorder = true; break; }
  auto inside = [&](const auto& in, auto& to) { gatherBy(in, order, to); };
  EngineParticles& p = s.p;
  inside(q.pos, p.pos); inside(q.vel, p.vel); inside(q.omega, p.omega); inside(q.force, p.force);
  inside(q.torque, p.torque); inside(q.radius, p.radius); inside(q.invMass, p.invMass);
  inside(q.invInertia, p.invInertia); inside(q.immobile, p.immobile); inside(q.mass, p.mass);
  inside(q.id, p.id);
  s.order = order;
  s.slotOf.resize(n);
  for (size_t k = 0; k < n; ++k) s.slotOf[order[k]] = static_cast<int32_t>(k);
  s.nMobile = static_cast<int>(mobile);
  s.time = st.time;
  s.programStart = st.programStart;
  s.program = st.program;
  s.steps = st.stepCount;
  // The second skin's width starts afresh, as in a new run from this state: the widths of a
  // resumed run are those of any run started from its checkpoint (no result depends on them).
  s.resetNearSkin();
  s.side.springs.clear();
  s.floor.springs.clear();
  s.ensureSizes();
  if (s.wallFriction) {
    if (st.sideWallSprings.size() == n) inside(st.sideWallSprings, s.side.springs);
    if (st.floorSprings.size() == n) inside(st.floorSprings, s.floor.springs);
  }
  std::fill(s.side.fz.begin(), s.side.fz.end(), 0.0);
  std::fill(s.floor.fz.begin(), s.floor.fz.end(), 0.0);
  s.classify();
  s.pubStale = true;
  auto freshList = [&] {
    s.list = NeighborList{};
    s.list.keepShear = s.pairFriction;
    s.list.listImmobilePairs = s.aids.extraWork.immobilePairs;
  };
  // Puts the saved springs on their list entries. A spring whose pair is not listed is refused,
  // unless `dropSeparated` and the pair does not touch: its force is zero and the next step
  // would clear it anyway.
  auto attachSprings = [&](bool dropSeparated) {
    if (!s.pairFriction) return true;
    for (const EngineState::PairSpring& ps : st.pairSprings) {
      const int a = s.slotOf[ps.i], b = s.slotOf[ps.j];
      const int e = s.list.find(std::min(a, b), std::max(a, b));
      // A saved spring is i's displacement against j; the entry's owner is the lower slot.
      if (e >= 0) { s.list.shear[e] = a < b ? ps.s : -ps.s; continue; }
      if (!dropSeparated) return false;
      if (norm(p.pos[a] - p.pos[b]) < p.radius[a] + p.radius[b])
        throw std::invalid_argument("engine state: spring of a touching pair not in the neighbour list");
    }
    return true;
  };
  // Rebuild from the positions of the saved list, in the saved order, so the entries, blocks
  // and with them the summation order match the run that saved this state: the continuation
  // is then bit-identical.
  bool attached = false;
  if (st.buildPos.size() == n) {
    for (size_t k = 0; k < n; ++k) p.pos[k] = st.buildPos[order[k]];
    freshList();
    s.rebuild(reorder, true);
    for (size_t k = 0; k < n; ++k) p.pos[k] = q.pos[s.order[k]];
    reorder = false;
    attached = attachSprings(false);
  }
  if (!attached) {
    // No saved list, or one a larger skin made (a state continued under another skin): the
    // list from the positions now holds every touching pair, which is all a spring needs.
    freshList();
    s.rebuild(reorder, true);
    attachSprings(true);
  }
  s.pubStale = true;
  s.list.builds = st.rebuildCount;
}

}  // namespace silodem
