#include "silodem/engine/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <omp.h>

#include "contact_law.h"
#include "neighbor_list.h"

namespace silodem {

std::string NumericalError::message() const {
  std::ostringstream s;
  s << "numerical failure at step " << step << ": " << quantity;
  if (particleId >= 0) s << " of particle " << particleId;
  s << " = " << value;
  if (limit > 0) s << " (limit " << limit << ")";
  return s.str();
}

struct Simulation::Impl {
  SceneConfig cfg;
  ParticleArrays p;
  NeighborList list;
  std::vector<Vec3> reacF, reacT;            // per-entry reaction for the partner
  std::vector<Vec3> wallShear, floorShear;   // per-particle wall springs
  std::vector<double> wallFz, floorFz;       // per-particle wall force z, for observables
  std::vector<double> threadMax;             // per-thread scratch of the step
  WallProgram program;
  double programStart = 0;
  double time = 0;
  int64_t steps = 0;
  bool listDirty = true;
  double maxOverlapAllowed = 0.1;
  double maxSpeedAllowed = 50;
  LawConstants lc{};
  bool pairFriction = false, wallFriction = false;

  using StepFn = void (*)(Impl&);
  StepFn stepFn = nullptr;

  void configure();
  void ensureSizes();
  void rebuild(const std::vector<Vec3>& from);
  template <NormalLaw L, bool PF, bool WF, bool RotAlways> static void stepOnce(Impl& s);
  template <NormalLaw L, bool PF, bool WF, bool Update>
  void wallContacts(int i, Vec3 v, Vec3 w, Vec3& F, Vec3& T, ContactRecord* rec, int* nrec);
  double wallVelocity() const { return program.velocity(time - programStart); }
  bool check(NumericalError* err) const;
  double maxOverlap() const;
};

void Simulation::Impl::configure() {
  const ContactParams& c = cfg.contact;
  lc = {c.kn, c.kt, c.gamma_n, c.gamma_t, cfg.dt, 1.0 / c.d_ref};
  pairFriction = c.pairFriction() || cfg.extraWork.tangential;
  wallFriction = (c.wallFriction() || cfg.extraWork.tangential) && (cfg.cylinderRadius > 0 || cfg.hasFloor);
  list.keepShear = pairFriction;
  list.listImmobilePairs = cfg.extraWork.immobilePairs;
  // The law and which frictional parts exist are fixed here, once: the step runs a
  // specialised loop without branches on them. (Rotation is integrated whenever there is
  // friction; RotAlways only matters for the frictionless kernels.)
  const bool rot = cfg.extraWork.rotation;
  auto pick = [rot](auto law, bool pf, bool wf) -> StepFn {
    constexpr NormalLaw L = decltype(law)::value;
    if (pf) return wf ? &stepOnce<L, true, true, false> : &stepOnce<L, true, false, false>;
    if (wf) return &stepOnce<L, false, true, false>;
    return rot ? &stepOnce<L, false, false, true> : &stepOnce<L, false, false, false>;
  };
  stepFn = c.law == NormalLaw::Hertz
               ? pick(std::integral_constant<NormalLaw, NormalLaw::Hertz>{}, pairFriction, wallFriction)
               : pick(std::integral_constant<NormalLaw, NormalLaw::Hooke>{}, pairFriction, wallFriction);
}

void Simulation::Impl::ensureSizes() {
  const size_t n = p.size();
  if (wallFriction) {
    wallShear.resize(n);
    floorShear.resize(n);
  }
  wallFz.resize(n);
  floorFz.resize(n);
}

void Simulation::Impl::rebuild(const std::vector<Vec3>& from) {
  list.build(from, p, cfg.skin, cfg.threads);
  reacF.resize(list.entries());
  reacT.resize(list.entries());
  listDirty = false;
}

template <NormalLaw L, bool PF, bool WF, bool Update>
inline void Simulation::Impl::wallContacts(int i, Vec3 v, Vec3 w, Vec3& F, Vec3& T, ContactRecord* rec,
                                             int* nrec) {
  const Vec3 r = p.pos[i];
  const double a = p.radius[i];
  const double m = p.mass[i];
  // Only a real step records the wall forces for observe(); an evaluation (contacts()) reads.
  if constexpr (Update) {
    wallFz[i] = 0;
    floorFz[i] = 0;
  }
  const double R = cfg.cylinderRadius;
  if (R > 0) {
    const double rho2 = r.x * r.x + r.y * r.y;
    const double lim = R - a;
    if (lim <= 0 || rho2 > lim * lim) {
      const double rho = std::sqrt(rho2);
      // A particle on the axis can only touch a wall narrower than itself; any normal will do.
      const Vec3 n = rho > 0 ? Vec3{-r.x / rho, -r.y / rho, 0} : Vec3{1, 0, 0};
      const Vec3 vrel = v - Vec3{0, 0, wallVelocity()} - a * cross(w, n);
      Vec3 scratch{};
      Vec3& s = WF ? wallShear[i] : scratch;
      const ContactResult c =
          contactForce<L, WF, Update>(rho + a - R, n, vrel, m, cfg.contact.mu_wall, lc, s);
      F += c.force;
      if constexpr (WF) T -= a * c.nxFt;
      if constexpr (Update) wallFz[i] = c.force.z;
      if (rec) rec[(*nrec)++] = {ContactKind::SideWall, i, -1, a * n, c.force, c.fn, c.ft, rho + a - R};
    } else if constexpr (WF && Update) {
      wallShear[i] = {};
    }
  }
  if (cfg.hasFloor) {
    const double h = r.z - cfg.floorZ;
    if (h < a) {
      const Vec3 n{0, 0, 1};
      const Vec3 vrel = v - a * cross(w, n);
      Vec3 scratch{};
      Vec3& s = WF ? floorShear[i] : scratch;
      const ContactResult c = contactForce<L, WF, Update>(a - h, n, vrel, m, cfg.contact.mu_wall, lc, s);
      F += c.force;
      if constexpr (WF) T -= a * c.nxFt;
      if constexpr (Update) floorFz[i] = c.force.z;
      if (rec) rec[(*nrec)++] = {ContactKind::Floor, i, -1, h * n, c.force, c.fn, c.ft, a - h};
    } else if constexpr (WF && Update) {
      floorShear[i] = {};
    }
  }
}

namespace {

template <class Body>
inline void staticFor(int n, Body& body) {
#pragma omp for schedule(static)
  for (int i = 0; i < n; ++i) body(i);
}

// Runs each stage over all particles, in order, every stage finished before the next starts.
// A single thread runs plain loops: an OpenMP team of one still costs microseconds a region.
template <class... Stages>
inline void parallelStages(int n, int threads, Stages&... stages) {
  if (threads <= 1) {
    (..., [&] { for (int i = 0; i < n; ++i) stages(i); }());
    return;
  }
#pragma omp parallel num_threads(threads)
  { (..., staticFor(n, stages)); }
}

}  // namespace

// One velocity-Verlet step (the integration LAMMPS's fix nve/sphere does):
//   1. half kick + drift, tracking the largest displacement since the last list build;
//   2. rebuild the neighbour list if that exceeds half the skin;
//   3. pair forces, each particle writing its own sum and a reaction per list entry;
//   4. gather the reactions, add walls, second half kick.
// No atomics anywhere, and the summation order is fixed by the list, so the result is
// bit-identical for any thread count.
template <NormalLaw L, bool PF, bool WF, bool RotAlways>
void Simulation::Impl::stepOnce(Impl& s) {
  constexpr bool Rot = PF || WF || RotAlways;  // without friction no torque can arise
  ParticleArrays& p = s.p;
  const int n = static_cast<int>(p.size());
  const double dt = s.cfg.dt, half = 0.5 * dt;
  // Largest squared displacement since the list build, one slot per thread (padded apart).
  constexpr int kPad = 8;
  double* threadMax = s.threadMax.data();
  for (int t = 0; t < s.cfg.threads; ++t) threadMax[t * kPad] = 0;
  auto drift = [&](int i) {
    if (p.immobile[i]) return;
    p.vel[i] += (half * p.invMass[i]) * p.force[i];
    p.pos[i] += dt * p.vel[i];
    if constexpr (Rot) p.omega[i] += (half * p.invInertia[i]) * p.torque[i];
    double& m = threadMax[omp_get_thread_num() * kPad];
    m = std::max(m, norm2(p.pos[i] - s.list.buildPos[i]));
  };
  parallelStages(n, s.cfg.threads, drift);
  double maxDisp2 = 0;
  for (int t = 0; t < s.cfg.threads; ++t) maxDisp2 = std::max(maxDisp2, threadMax[t * kPad]);
  s.time += dt;
  ++s.steps;
  const double halfSkin = 0.5 * s.cfg.skin;
  if (s.listDirty || s.cfg.forceRebuildEveryStep || maxDisp2 > halfSkin * halfSkin) s.rebuild(p.pos);

  const Vec3 g = s.cfg.gravity;
  const double mu = s.cfg.contact.mu;
  const int32_t* __restrict off = s.list.offsets.data();
  const int32_t* __restrict partner = s.list.partner.data();
  Vec3* __restrict shear = PF ? s.list.shear.data() : nullptr;
  Vec3* __restrict reacF = s.reacF.data();
  Vec3* __restrict reacT = s.reacT.data();
  const LawConstants lc = s.lc;
  // Dashpots see the half-step velocities, as in LAMMPS (tests measure what that costs).
  const Vec3* __restrict vp = p.vel.data();
  const Vec3* __restrict wp = p.omega.data();
  // Raw restrict pointers: the stores below cannot then alias the particle arrays, so the
  // compiler keeps array bases and per-particle values in registers across the inner loop.
  const Vec3* __restrict pos = p.pos.data();
  const double* __restrict rad = p.radius.data();
  const double* __restrict invMass = p.invMass.data();
  const double* __restrict mass = p.mass.data();
  const uint8_t* __restrict immobile = p.immobile.data();
  Vec3* __restrict force = p.force.data();
  Vec3* __restrict torque = p.torque.data();
  auto pairs = [&](int i) {
      const Vec3 ri = pos[i], vi = vp[i], wi = wp[i];
      const double ai = rad[i], imi = invMass[i];
      Vec3 F = immobile[i] ? Vec3{} : mass[i] * g;
      Vec3 T{};
      const int eEnd = off[i + 1];
      for (int e = off[i]; e < eEnd; ++e) {
        const int j = partner[e];
        const Vec3 d = ri - pos[j];
        const double r2 = norm2(d);
        const double rs = ai + rad[j];
        if (r2 >= rs * rs) {
          if constexpr (PF) shear[e] = {};
          reacF[e] = {};
          if constexpr (PF) reacT[e] = {};
          continue;
        }
        const double r = std::sqrt(r2);
        const Vec3 nrm = r > 0 ? (1.0 / r) * d : Vec3{0, 0, 1};
        Vec3 vrel = vi - vp[j];
        // The rotational part of the surface velocity is tangential: only friction sees it.
        if constexpr (PF) vrel -= cross(ai * wi + rad[j] * wp[j], nrm);
        const double meff = 1.0 / (imi + invMass[j]);
        Vec3 dummy{};
        const ContactResult c =
            contactForce<L, PF, true>(rs - r, nrm, vrel, meff, mu, lc, PF ? shear[e] : dummy);
        F += c.force;
        reacF[e] = c.force;
        if constexpr (PF) {
          T -= ai * c.nxFt;
          reacT[e] = c.nxFt;
        }
      }
      force[i] = F;
      if constexpr (Rot) torque[i] = T;
  };
    const int32_t* roff = s.list.revOffsets.data();
    const int32_t* rent = s.list.revEntries.data();
  auto gather = [&](int k) {
      Vec3 F = p.force[k], T{};
      if constexpr (Rot) T = p.torque[k];
      const double ak = p.radius[k];
      for (int q = roff[k]; q < roff[k + 1]; ++q) {
        const int e = rent[q];
        F -= reacF[e];
        if constexpr (PF) T -= ak * reacT[e];
      }
      if (!p.immobile[k]) {
        s.wallContacts<L, PF, WF, true>(k, vp[k], wp[k], F, T, nullptr, nullptr);
        p.vel[k] += (half * p.invMass[k]) * F;
        if constexpr (Rot) p.omega[k] += (half * p.invInertia[k]) * T;
      }
      p.force[k] = F;
      if constexpr (Rot) p.torque[k] = T;
  };
  // Every pair sum and reaction must exist before any particle gathers: two stages.
  parallelStages(n, s.cfg.threads, pairs, gather);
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

Simulation::Simulation(const SceneConfig& config) : impl_(std::make_unique<Impl>()) {
  if (!(config.dt > 0)) throw std::invalid_argument("SceneConfig.dt must be > 0");
  if (config.skin < 0) throw std::invalid_argument("SceneConfig.skin must be >= 0");
  if (config.threads < 1) throw std::invalid_argument("SceneConfig.threads must be >= 1");
  impl_->cfg = config;
  impl_->threadMax.assign(8 * config.threads, 0.0);
  impl_->configure();
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

size_t Simulation::addParticle(Vec3 pos, double radius, double mass, bool immobile, Vec3 vel,
                               Vec3 omega) {
  if (!(radius > 0) || !(mass > 0)) throw std::invalid_argument("particle radius and mass must be > 0");
  ParticleArrays& p = impl_->p;
  p.pos.push_back(pos);
  p.vel.push_back(immobile ? Vec3{} : vel);
  p.omega.push_back(immobile ? Vec3{} : omega);
  p.force.push_back(immobile ? Vec3{} : mass * impl_->cfg.gravity);
  p.torque.push_back({});
  p.radius.push_back(radius);
  p.mass.push_back(mass);
  p.invMass.push_back(immobile ? 0.0 : 1.0 / mass);
  p.invInertia.push_back(immobile ? 0.0 : 1.0 / (0.4 * mass * radius * radius));
  p.immobile.push_back(immobile ? 1 : 0);
  p.id.push_back(static_cast<int64_t>(p.id.size()));
  impl_->ensureSizes();
  impl_->listDirty = true;
  return p.size() - 1;
}

void Simulation::setWallProgram(const WallProgram& program) {
  impl_->program = program;
  impl_->programStart = impl_->time;
}

bool Simulation::step(int64_t n, NumericalError* error) {
  Impl& s = *impl_;
  if (s.list.buildPos.size() != s.p.size()) s.listDirty = true;
  if (s.listDirty) s.rebuild(s.p.pos);
  constexpr int64_t kCheckEvery = 200;
  for (int64_t k = 0; k < n; ++k) {
    s.stepFn(s);
    if ((s.steps % kCheckEvery == 0 || k == n - 1) && !s.check(error)) return false;
  }
  return true;
}

const ParticleArrays& Simulation::particles() const { return impl_->p; }
const SceneConfig& Simulation::config() const { return impl_->cfg; }
double Simulation::time() const { return impl_->time; }
int64_t Simulation::stepCount() const { return impl_->steps; }
int64_t Simulation::rebuildCount() const { return impl_->list.builds; }
int64_t Simulation::neighborEntries() const { return static_cast<int64_t>(impl_->list.entries()); }
void Simulation::setMaxOverlapAllowed(double d) { impl_->maxOverlapAllowed = d; }
void Simulation::setMaxSpeedAllowed(double v) { impl_->maxSpeedAllowed = v; }
void Simulation::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  impl_->cfg.threads = threads;
  impl_->threadMax.assign(8 * threads, 0.0);
}

Observables Simulation::observe() const {
  const Impl& s = *impl_;
  const ParticleArrays& p = s.p;
  Observables o;
  o.time = s.time;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.immobile[i]) {
      o.baseLoad -= p.force[i].z;
      continue;
    }
    o.kineticTranslational += 0.5 * p.mass[i] * norm2(p.vel[i]);
    o.kineticRotational += 0.5 / p.invInertia[i] * norm2(p.omega[i]);
    o.baseLoad += s.floorFz[i];
    o.sideWallLoad += s.wallFz[i];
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

std::vector<ContactRecord> Simulation::contacts() const {
  // Evaluation only: with Update = false the wall kernel writes nothing, so the const_cast is
  // just to share the step's (non-const) kernel.
  Impl& s = const_cast<Impl&>(*impl_);
  std::vector<ContactRecord> out;
  if (s.list.buildPos.size() != s.p.size()) return out;
  const ParticleArrays& p = s.p;
  const int n = static_cast<int>(p.size());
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
        out.push_back({ContactKind::Pair, i, j, d, c.force, c.fn, c.ft, rs - r});
      }
      if (p.immobile[i]) continue;
      ContactRecord rec[2];
      int nrec = 0;
      Vec3 F{}, T{};
      s.wallContacts<L, PF, WF, false>(i, p.vel[i], p.omega[i], F, T, rec, &nrec);
      for (int k = 0; k < nrec; ++k) out.push_back(rec[k]);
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
  const ParticleArrays& p = impl_->p;
  double e = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (!p.immobile[i]) e -= p.mass[i] * dot(impl_->cfg.gravity, p.pos[i]);
  return e;
}

EngineState Simulation::saveState() const {
  const Impl& s = *impl_;
  EngineState st;
  st.particles = s.p;
  st.time = s.time;
  st.programStart = s.programStart;
  st.program = s.program;
  st.stepCount = s.steps;
  st.buildPos = s.list.buildPos;
  st.rebuildCount = s.list.builds;
  if (s.pairFriction && s.list.buildPos.size() == s.p.size()) {
    const int n = static_cast<int>(s.p.size());
    for (int i = 0; i < n; ++i)
      for (int e = s.list.offsets[i]; e < s.list.offsets[i + 1]; ++e) {
        const Vec3 sh = s.list.shear[e];
        if (sh.x != 0 || sh.y != 0 || sh.z != 0) st.pairSprings.push_back({i, s.list.partner[e], sh});
      }
  }
  st.sideWallSprings = s.wallShear;
  st.floorSprings = s.floorShear;
  return st;
}

void Simulation::loadState(const EngineState& st) {
  Impl& s = *impl_;
  const size_t n = st.particles.size();
  const ParticleArrays& q = st.particles;
  for (auto sz : {q.vel.size(), q.omega.size(), q.force.size(), q.torque.size(), q.radius.size(),
                  q.invMass.size(), q.invInertia.size(), q.immobile.size(), q.mass.size(), q.id.size()})
    if (sz != n) throw std::invalid_argument("engine state: particle arrays differ in length");
  s.p = st.particles;
  s.time = st.time;
  s.programStart = st.programStart;
  s.program = st.program;
  s.steps = st.stepCount;
  s.ensureSizes();
  if (s.wallFriction) {
    if (st.sideWallSprings.size() == n) s.wallShear = st.sideWallSprings;
    if (st.floorSprings.size() == n) s.floorShear = st.floorSprings;
  }
  auto freshList = [&] {
    s.list = NeighborList{};
    s.list.keepShear = s.pairFriction;
    s.list.listImmobilePairs = s.cfg.extraWork.immobilePairs;
  };
  // Puts the saved springs on their list entries. A spring whose pair is not listed is refused,
  // unless `dropSeparated` and the pair does not touch: its force is zero and the next step
  // would clear it anyway.
  auto attachSprings = [&](bool dropSeparated) {
    if (!s.pairFriction) return true;
    for (const EngineState::PairSpring& ps : st.pairSprings) {
      if (ps.i < 0 || static_cast<size_t>(ps.i) >= n || ps.j < 0 || static_cast<size_t>(ps.j) >= n)
        throw std::invalid_argument("engine state: spring refers to a missing particle");
      bool found = false;
      for (int e = s.list.offsets[ps.i]; e < s.list.offsets[ps.i + 1]; ++e)
        if (s.list.partner[e] == ps.j) { s.list.shear[e] = ps.s; found = true; break; }
      if (found) continue;
      if (!dropSeparated) return false;
      if (norm(s.p.pos[ps.i] - s.p.pos[ps.j]) < s.p.radius[ps.i] + s.p.radius[ps.j])
        throw std::invalid_argument("engine state: spring of a touching pair not in the neighbour list");
    }
    return true;
  };
  freshList();
  // Rebuild from the positions of the saved list so the entry order, and with it the summation
  // order, matches the run that saved this state: the continuation is then bit-identical.
  bool attached = false;
  if (st.buildPos.size() == n) {
    std::vector<Vec3> from = st.buildPos;
    s.rebuild(from);
    attached = attachSprings(false);
  }
  if (!attached) {
    // No saved list, or one a larger skin made (a state continued under another skin): the
    // list from the positions now holds every touching pair, which is all a spring needs.
    freshList();
    std::vector<Vec3> from = s.p.pos;
    s.rebuild(from);
    attachSprings(true);
  }
  s.list.builds = st.rebuildCount;
}

}  // namespace silodem
