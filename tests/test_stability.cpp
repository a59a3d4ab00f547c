// Stability at the extremes: time steps around the stability limit, wall speeds from 1e-5 to
// 1 d/tau, friction off and huge, Hertzian contacts, a grain on the axis, grains that start
// overlapping, a single grain, an empty container, and a packing at rest for 1e6 steps.
// Each test says what silodem does at the extreme and asserts the numbers that show it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "free_space.h"
#include "silodem/engine/simulation.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/measurements.h"
#include "silodem/studies/scene_checks.h"
#include "silodem/studies/scenes.h"

using namespace silodem;
using namespace silodem::studies;

namespace {

constexpr double kKn = 2e5;  // the paper's k_n, mg/d (SceneConfig's default)

using silodem::testing::freeSpace;

// Velocity Verlet's limit dt = 2/omega_0, omega_0 = sqrt(k_n/m_eff).
double verletLimit(double meff) { return 2 / std::sqrt(kKn / meff); }

// Two equal spheres meeting head on at relative speed v0; `phase` in [0, 1) shifts where within
// a step the surfaces first touch. Returns the restitution (relative speed out / in).
struct Bounce {
  double restitution;
  double contactTime;
  double maxOverlap;
  bool ok;
};
Bounce pairBounce(const SceneConfig& c, double v0, double phase) {
  Simulation sim(c);
  const double gap = 0.01 + 0.5 * phase * v0 * c.dt;
  sim.addParticle({-0.5 - gap, 0, 0}, 0.5, 1, false, {0.5 * v0, 0, 0});
  sim.addParticle({0.5 + gap, 0, 0}, 0.5, 1, false, {-0.5 * v0, 0, 0});
  int inContact = 0;
  double maxOverlap = 0;
  bool ok = true;
  for (int k = 0; k < 200000 && ok; ++k) {
    ok = sim.step(1);
    const auto& p = sim.particles();
    const double g = std::fabs(p.pos[1].x - p.pos[0].x) - 1.0;
    maxOverlap = std::max(maxOverlap, -g);
    if (g < 0) ++inContact;
    else if (inContact > 0) break;
  }
  const auto& p = sim.particles();
  return {(p.vel[1].x - p.vel[0].x) / v0, inContact * c.dt, maxOverlap, ok};
}

struct PhaseRange {
  double mean = 0, min = 1e300, max = -1e300;
};
template <class F>
PhaseRange overPhases(F bounce, int phases = 16) {
  PhaseRange r;
  for (int k = 0; k < phases; ++k) {
    const double e = bounce((k + 0.5) / phases);
    r.mean += e / phases;
    r.min = std::min(r.min, e);
    r.max = std::max(r.max, e);
  }
  return r;
}

double analyticRestitution(double meff, double kn = kKn, double gn = 50) {
  const double omega = std::sqrt(kn / meff - gn * gn / 4);
  return std::exp(-gn * M_PI / omega / 2);
}

// The quick upward sweep, which validates as it stands, with another time step.
StudyConfig quickWithDt(double dt) {
  StudyConfig c = presetConfig("upward-sweep", "quick");
  c.model.dt = dt;
  return c;
}

// A frictional sphere that cannot roll (infinite moment of inertia, set through the engine
// state): pressed on the side wall at +x by the horizontal part of gravity, pulled down by a
// vertical part that exactly balances the wall's Coulomb limit, mu_w g_n. It therefore slides
// at the wall's speed for as long as the wall moves, and the wall's tangential spring takes one
// increment v_w dt per step. It starts in normal equilibrium with the spring already at the
// limit, so there is no transient.
Simulation slidingOnWall(double wallSpeed) {
  SceneConfig c;
  c.cylinderRadius = 5;
  c.hasFloor = false;
  const double gn = 1 / std::sqrt(1.25);
  c.gravity = {gn, 0, -c.contact.mu_wall * gn};
  Simulation sim(c);
  sim.addParticle({4.5 + gn / c.contact.kn, 0, 0}, 0.5, 1);
  EngineState st = sim.saveState();
  st.particles.invInertia[0] = 0;
  // The force of the first half kick: in balance, not gravity alone as addParticle assumes.
  st.particles.force[0] = {};
  // F_t = -k_t s on the sphere: s along -z pulls it up. 1 % beyond the limit: the first step
  // rescales it onto the limit.
  st.sideWallSprings.assign(1, Vec3{0, 0, -1.01 * c.contact.mu_wall * gn / c.contact.kt});
  sim.loadState(st);
  sim.setWallProgram(WallProgram({{1e9, wallSpeed}}));
  return sim;
}

struct SlideStats {
  double maxRatioError = 0;  // max | |F_t| / (mu_w |F_n|) - 1 |
  double minUpward = 1;      // min F_t . z / |F_t|: the friction drags the sphere up
  double maxSphereSpeed = 0; // d/tau
  int samples = 0;
};
SlideStats slide(Simulation& sim, int64_t steps, int64_t sampleEvery) {
  SlideStats s;
  const double mu = sim.config().contact.mu_wall;
  for (int64_t done = 0; done < steps; done += sampleEvery) {
    EXPECT_TRUE(sim.step(sampleEvery));
    const std::vector<ContactRecord> cs = sim.contacts();
    EXPECT_EQ(cs.size(), 1u) << "the sphere lost the wall at step " << sim.stepCount();
    if (cs.size() != 1) break;
    const ContactRecord& r = cs[0];
    const Vec3 fn = -r.fn * Vec3{1, 0, 0};  // the wall pushes the sphere towards the axis
    const Vec3 ft = r.force - fn;
    s.maxRatioError = std::max(s.maxRatioError, std::fabs(r.ft / (mu * r.fn) - 1));
    s.minUpward = std::min(s.minUpward, ft.z / norm(ft));
    s.maxSphereSpeed = std::max(s.maxSphereSpeed, norm(sim.particles().vel[0]));
    ++s.samples;
  }
  return s;
}

// A sphere falling obliquely onto the floor at (vx, 0, -vz).
struct Impact {
  Vec3 vIn, vOut, wOut;
  double energyIn, energyOut;
};
Impact floorImpact(double mu, Vec3 v) {
  SceneConfig c;
  c.cylinderRadius = 0;
  c.gravity = {0, 0, 0};
  c.contact.mu = mu;
  c.contact.mu_wall = mu;
  Simulation sim(c);
  sim.addParticle({0, 0, 0.51}, 0.5, 1, false, v);
  const double e0 = sim.observe().kineticTranslational;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    EXPECT_TRUE(sim.step(1));
    const bool in = sim.particles().pos[0].z < 0.5;
    if (in) touched = true;
    else if (touched) break;
  }
  EXPECT_TRUE(touched);
  const Observables o = sim.observe();
  return {v, sim.particles().vel[0], sim.particles().omega[0], e0,
          o.kineticTranslational + o.kineticRotational};
}

// A settled column of `n` grains on a rough base in R = 3 d.
Simulation settledColumn(int n, double threshold, uint64_t seed) {
  SceneConfig c;
  c.cylinderRadius = 3;
  Simulation sim(c);
  std::mt19937_64 rng(seed);
  BaseSpec b;
  b.radius = 3;
  addRoughBase(sim, b, rng);
  addLatticeColumn(sim, 3, 3.0, n, 1.1, rng);
  EXPECT_TRUE(settle(sim, threshold, 100.0));
  return sim;
}

}  // namespace

// ---- time step around the stability limit ---------------------------------------------------

// validate() knows two limits: velocity Verlet's dt <= 2/omega_0 = 3.16e-3 tau (m_eff = m/2) and
// at least 10 steps per contact, dt <= t_c/10 = 4.97e-4 tau. The second is always the stricter
// one (t_c/10 = pi/(10 omega) < 2/omega_0 whenever a grain bounces), so 0.5, 0.9 and 1.0 times
// the Verlet limit are already refused for resolving a contact in under 10 steps, and 1.1 times
// for instability. Nothing that validates can reach the unstable regime.
TEST(StabilityLimit, ValidateRefusesFromHalfTheVerletLimitUp) {
  const double limit = verletLimit(0.5);
  EXPECT_NEAR(limit, 3.162e-3, 1e-6);
  const double tc = M_PI / std::sqrt(kKn / 0.5 - 50.0 * 50.0 / 4);
  EXPECT_NEAR(tc / 10, 4.97e-4, 1e-6);
  EXPECT_NO_THROW(validate(quickWithDt(1e-4)));
  EXPECT_NO_THROW(validate(quickWithDt(0.999 * tc / 10)));
  EXPECT_THROW(validate(quickWithDt(1.001 * tc / 10)), ConfigError);
  struct Case { double factor; const char* problem; };
  for (const Case& k : {Case{0.5, "fewer than 10 steps per contact"}, Case{0.9, "fewer than 10 steps per contact"},
                        Case{1.0, "fewer than 10 steps per contact"}, Case{1.1, "velocity Verlet is unstable"}}) {
    try {
      validate(quickWithDt(k.factor * limit));
      ADD_FAILURE() << "dt = " << k.factor << " x limit validated";
    } catch (const ConfigError& e) {
      std::printf("dt = %.1f x 2/omega_0: %s\n", k.factor, e.what());
      EXPECT_EQ(e.field, "model.dt");
      EXPECT_NE(e.problem.find(k.problem), std::string::npos) << e.what();
    }
  }
}

// What the engine does if asked anyway (it checks nothing about dt): a head-on collision of two
// spheres at 0.5 to 1.1 times the Verlet limit lasts 1-3 steps, and its outcome depends on where
// within a step the surfaces meet. Already at 0.5 x the restitution is off by several percent
// across impact phases; from 0.9 x some impacts come out faster than they went in (energy made
// from nothing). At 0.1 x (inside the 10-steps rule) the restitution holds to 1.5 %.
TEST(StabilityLimit, CollisionIsGarbageLongBeforeItIsUnstable) {
  const double exact = analyticRestitution(0.5);
  const double limit = verletLimit(0.5);
  auto at = [&](double factor) {
    const SceneConfig c = freeSpace(factor * limit);
    return overPhases([&](double ph) {
      const Bounce b = pairBounce(c, 1.0, ph);
      EXPECT_TRUE(b.ok);
      EXPECT_TRUE(std::isfinite(b.restitution));
      return b.restitution;
    });
  };
  const PhaseRange good = at(0.1);
  EXPECT_LT(std::max(good.max - exact, exact - good.min), 0.015);
  double worstError[4];
  const double factors[4] = {0.5, 0.9, 1.0, 1.1};
  for (int k = 0; k < 4; ++k) {
    const PhaseRange r = at(factors[k]);
    worstError[k] = std::max(r.max - exact, exact - r.min);
    std::printf("dt = %.1f x limit: restitution %.3f .. %.3f (mean %.3f; exact %.3f)\n", factors[k], r.min,
                r.max, r.mean, exact);
    EXPECT_GT(worstError[k], 0.03) << "dt = " << factors[k] << " x limit";
    if (factors[k] >= 0.9) EXPECT_GT(r.max, 1.0) << "dt = " << factors[k] << " x limit";
    EXPECT_LT(r.max, 50.0);  // garbage, but finite garbage: a single impact cannot run away
  }
}

// A lasting contact: a sphere on the floor (m_eff = m, limit 2/sqrt(k_n) = 4.47e-3 tau). Set down
// just touching, it comes to rest at its static overlap m g/k_n at 0.5 and 0.9 x the limit; at
// 1.0 and 1.1 x it is thrown off the floor, more than 10 d high, and keeps bouncing. The margin
// near the limit is thin: the discrete oscillation is far from the true one there (at 0.9 x it
// runs 24 % fast, cos(omega' dt) = 1 - (omega dt)^2/2), and each opening and closing of the
// contact part-way through a step pumps energy in. Set down at its static overlap instead, the
// first half kick still uses gravity alone (addParticle cannot know the contact), a disturbance
// the size of the static overlap: that is enough to throw the sphere off at 0.9 x, while at 0.5 x
// it settles. The engine's own check (NaN, or an overlap above max_overlap every 200 steps) does
// not notice: a grain thrown high has no overlap when checked. Hence validate() refuses far
// earlier.
TEST(StabilityLimit, RestingContactIsThrownOffNearTheVerletLimit) {
  const double limit = verletLimit(1.0);
  auto highest = [&](double factor, double z0, bool* ok, double* zEnd) {
    SceneConfig c;
    c.cylinderRadius = 0;
    c.dt = factor * limit;
    Simulation sim(c);
    sim.addParticle({0, 0, z0}, 0.5, 1);
    double maxZ = 0;
    *ok = true;
    NumericalError err;
    for (int k = 0; k < 200 && *ok; ++k) {
      *ok = sim.step(100, &err);
      maxZ = std::max(maxZ, sim.particles().pos[0].z);
    }
    *zEnd = sim.particles().pos[0].z;
    std::printf("sphere on the floor from z = 0.5 - %.0f/k_n, dt = %.1f x limit: highest z %.6g d in %lld "
                "steps%s%s\n", (0.5 - z0) * kKn, factor, maxZ, static_cast<long long>(sim.stepCount()),
                *ok ? "" : "; engine stopped: ", *ok ? "" : err.message().c_str());
    return maxZ;
  };
  const double rest = 0.5 - 1 / kKn;
  bool ok;
  double zEnd;
  for (double factor : {0.5, 0.9}) {
    EXPECT_LT(highest(factor, 0.5, &ok, &zEnd), 0.5);
    EXPECT_TRUE(ok);
    EXPECT_NEAR(zEnd, rest, 1e-9) << "dt = " << factor << " x limit";
  }
  for (double factor : {1.0, 1.1}) {
    // Thrown more than 10 d high, or stopped by the engine.
    const double zMax = highest(factor, 0.5, &ok, &zEnd);
    EXPECT_TRUE(!ok || zMax > 10) << "dt = " << factor << " x limit stayed bounded";
  }
  EXPECT_LT(highest(0.5, rest, &ok, &zEnd), 0.5);
  EXPECT_NEAR(zEnd, rest, 1e-9);
  EXPECT_GT(highest(0.9, rest, &ok, &zEnd), 10.0);
}

// ---- wall speeds from 1e-5 to 1 d/tau ----------------------------------------------------------

// 1e7 steps of 1e-9 d each (1000 tau): the sliding contact must sit exactly on the Coulomb limit
// at every sample, the friction must keep pulling up, and the sphere, held by an exact balance,
// must stay at rest while the wall passes it by 0.01 d. (52 s on a busy 2-core VM: the engine's
// two OpenMP regions a step cost ~5 us even on one thread, 100x the physics of one grain.)
TEST(ExtremeWallSpeed, SlowWallTangentialSpringKeepsPrecisionOver1e7Steps) {
  const double v = 1e-5;
  Simulation sim = slidingOnWall(v);
  const double z0 = sim.particles().pos[0].z;
  const SlideStats s = slide(sim, 10000000, 100000);
  const double dzWall = sim.observe().wallDisplacement;
  const double dzSphere = sim.particles().pos[0].z - z0;
  std::printf("v_w = 1e-5: %d samples, max | |F_t|/(mu F_n) - 1 | = %.3g, wall moved %.9g d, sphere %.3g d\n",
              s.samples, s.maxRatioError, dzWall, dzSphere);
  EXPECT_EQ(s.samples, 100);
  EXPECT_LT(s.maxRatioError, 1e-9);
  EXPECT_GT(s.minUpward, 1 - 1e-12);
  // The engine's clock is a running sum t += dt: after 1e7 steps it is 1.8e-7 tau short of
  // 1e7 dt (2e-10 relative), and the wall displacement v t inherits that.
  std::printf("clock after 1e7 steps: t - 1e7 dt = %.3g tau\n", sim.time() - 1e7 * 1e-4);
  EXPECT_NEAR(sim.time(), 1e7 * 1e-4, 1e-6);
  EXPECT_NEAR(dzWall, v * 1e7 * 1e-4, 1e-11);
  // The balance holds to round-off: the sphere drifts by far less than the wall moves.
  EXPECT_LT(std::fabs(dzSphere), 1e-3 * dzWall);
  EXPECT_LT(s.maxSphereSpeed, 1e-2 * v);
  // The stored spring is the one at the limit: |s| = mu_w F_n / k_t.
  const EngineState st = sim.saveState();
  const ContactParams& k = sim.config().contact;
  const double fn = sim.contacts()[0].fn;
  EXPECT_NEAR(norm(st.sideWallSprings[0]) * k.kt / (k.mu_wall * fn), 1.0, 1e-9);
}

TEST(ExtremeWallSpeed, FastWallSlidesAtCoulombLimit) {
  const double v = 1.0;
  Simulation sim = slidingOnWall(v);
  const double z0 = sim.particles().pos[0].z;
  const SlideStats s = slide(sim, 100000, 1000);
  EXPECT_EQ(s.samples, 100);
  EXPECT_LT(s.maxRatioError, 1e-9);
  EXPECT_GT(s.minUpward, 1 - 1e-12);
  EXPECT_NEAR(sim.observe().wallDisplacement, 10.0, 1e-9);
  EXPECT_LT(std::fabs(sim.particles().pos[0].z - z0), 1e-6);
  EXPECT_LT(s.maxSphereSpeed, 1e-6 * v);
}

// ---- friction off and huge --------------------------------------------------------------------

// mu = 0 selects the frictionless kernel: no tangential force at all, so an oblique impact keeps
// its tangential velocity bit for bit and never spins the sphere; the normal restitution is the
// wall's closed form.
TEST(ExtremeFriction, ZeroFrictionKeepsTangentialVelocityExactly) {
  EXPECT_NO_THROW([] {
    StudyConfig c = quickWithDt(1e-4);
    c.model.contact.mu = c.model.contact.mu_wall = 0;
    validate(c);
  }());
  const Impact im = floorImpact(0.0, {0.7, 0.3, -1.0});
  EXPECT_EQ(im.vOut.x, 0.7);
  EXPECT_EQ(im.vOut.y, 0.3);
  EXPECT_EQ(norm(im.wOut), 0.0);
  EXPECT_NEAR(im.vOut.z, analyticRestitution(1.0), 0.005);
}

// mu = 10 (validate allows up to 100): contacts essentially never slide. An oblique impact must
// still lose energy (the tangential spring stores and returns, it does not create), and a
// sphere on a slope of tan(theta) = 3, which slides at mu = 0.5, rolls without slipping.
TEST(ExtremeFriction, HugeFrictionDissipatesAndRolls) {
  EXPECT_NO_THROW([] {
    StudyConfig c = quickWithDt(1e-4);
    c.model.contact.mu = c.model.contact.mu_wall = 10;
    validate(c);
  }());
  for (Vec3 v : {Vec3{0.5, 0, -1}, Vec3{3, 0, -1}, Vec3{0.1, 0, -3}}) {
    const Impact im = floorImpact(10.0, v);
    std::printf("mu = 10 impact (%.1f, %.1f): out v = (%.4f, %.4f), w_y = %.4f, energy %.4f -> %.4f\n", v.x,
                v.z, im.vOut.x, im.vOut.z, im.wOut.y, im.energyIn, im.energyOut);
    EXPECT_LT(im.energyOut, im.energyIn);
    EXPECT_LE(std::fabs(im.vOut.x), std::fabs(v.x));
    EXPECT_TRUE(std::isfinite(im.wOut.y));
  }
  // Rolling down a slope: F_t = (2/7) m g sin(theta), far below the limit.
  SceneConfig c;
  c.cylinderRadius = 0;
  c.contact.mu = c.contact.mu_wall = 10;
  const double th = std::atan(3.0);
  c.gravity = {std::sin(th), 0, -std::cos(th)};
  Simulation sim(c);
  sim.addParticle({0, 0, 0.5}, 0.5, 1);
  ASSERT_TRUE(sim.step(20000));
  double meanFt = 0, maxZeta = 0;
  const int samples = 10000;
  for (int k = 0; k < samples; ++k) {
    ASSERT_TRUE(sim.step(1));
    const std::vector<ContactRecord> cs = sim.contacts();
    ASSERT_EQ(cs.size(), 1u);
    meanFt += -cs[0].force.x / samples;
    maxZeta = std::max(maxZeta, cs[0].ft / (10 * cs[0].fn));
  }
  EXPECT_NEAR(meanFt, 2.0 / 7.0 * std::sin(th), 0.01 * std::sin(th));
  // Mean zeta (2/7) tan(theta) / mu = 0.086; the undamped tangential spring (gamma_t = 0) rings
  // about it, but stays far from sliding.
  EXPECT_LT(maxZeta, 0.3);
  // Rolling: the contact point is at rest, v_x = a w_y.
  const Vec3 vel = sim.particles().vel[0], w = sim.particles().omega[0];
  EXPECT_NEAR(vel.x, 0.5 * w.y, 1e-3 * std::fabs(vel.x));
}

// ---- Hertzian contacts --------------------------------------------------------------------------

// F_n = k_n sqrt(delta/d) delta. Without damping: restitution 1, largest overlap
// (5 m_eff v^2 / (4 k_n))^(2/5), contact time 2.9432 delta_max / v (so ~ v^(-1/5)). With
// the default damping the restitution falls with impact speed, as the sqrt(delta) factor
// stiffens the dashpot of a deeper contact. At rest on the floor: delta = (m g / k_n)^(2/3).
TEST(Hertz, ElasticImpactMatchesClosedForm) {
  SceneConfig c = freeSpace(1e-4);
  c.contact.law = NormalLaw::Hertz;
  c.contact.gamma_n = 0;
  for (double v : {1.0, 0.1}) {
    double meanE = 0, meanT = 0, meanD = 0;
    const int phases = 8;
    for (int k = 0; k < phases; ++k) {
      const Bounce b = pairBounce(c, v, (k + 0.5) / phases);
      ASSERT_TRUE(b.ok);
      meanE += b.restitution / phases;
      meanT += b.contactTime / phases;
      meanD += b.maxOverlap / phases;
    }
    const double dMax = std::pow(5 * 0.5 * v * v / (4 * kKn), 0.4);
    const double tc = 2.9432 * dMax / v;
    std::printf("Hertz v = %g: e = %.6f, t_c = %.5g (closed form %.5g), delta_max = %.5g (%.5g)\n", v, meanE,
                meanT, tc, meanD, dMax);
    EXPECT_NEAR(meanE, 1.0, 1e-4);
    EXPECT_NEAR(meanT, tc, 0.01 * tc);
    EXPECT_NEAR(meanD, dMax, 0.005 * dMax);
  }
}

TEST(Hertz, DampedRestitutionFallsWithSpeedAndRestsAtStaticOverlap) {
  SceneConfig c = freeSpace(1e-4);
  c.contact.law = NormalLaw::Hertz;
  auto e = [&](double v) { return overPhases([&](double ph) { return pairBounce(c, v, ph).restitution; }, 8).mean; };
  const double eSlow = e(0.1), eFast = e(3.0);
  std::printf("Hertz damped: e(0.1) = %.4f, e(3) = %.4f\n", eSlow, eFast);
  EXPECT_GT(eSlow, eFast + 0.01);
  EXPECT_GT(eFast, 0.3);
  EXPECT_LT(eSlow, 1.0);
  {
    StudyConfig s = quickWithDt(1e-4);
    s.model.contact.law = NormalLaw::Hertz;
    EXPECT_NO_THROW(validate(s));
  }
  SceneConfig r;
  r.cylinderRadius = 0;
  r.contact.law = NormalLaw::Hertz;
  Simulation sim(r);
  const double deltaRest = std::pow(1 / kKn, 2.0 / 3.0);
  // Start 10 % short of the static overlap; the dashpot is weak at so small an overlap
  // (gamma_n sqrt(delta) ~ 1/tau), so the ring-down takes ~20 tau.
  sim.addParticle({0, 0, 0.5 - 0.9 * deltaRest}, 0.5, 1);
  ASSERT_TRUE(sim.step(300000));
  const double delta = 0.5 - sim.particles().pos[0].z;
  std::printf("Hertz at rest: delta = %.9g, closed form %.9g\n", delta, deltaRest);
  EXPECT_NEAR(delta, deltaRest, 1e-6 * deltaRest);
  EXPECT_NEAR(sim.observe().baseLoad, 1.0, 1e-6);
}

// ---- a grain exactly on the axis ---------------------------------------------------------------

// On the axis the side-wall normal -(x, y)/rho is undefined; such a grain cannot touch a wall
// wider than itself, and nothing may divide by rho = 0. A stack of three grains on the axis under
// a moving wall stays exactly on it (all forces are along z), finite, with the floor carrying 3 mg,
// and the stress measurement, whose sigma_rr needs e_r = (x, y)/r, stays finite there too.
TEST(OnAxis, StackOnTheAxisStaysOnItAndMeasures) {
  SceneConfig c;
  c.cylinderRadius = 3;
  Simulation sim(c);
  for (int k = 0; k < 3; ++k) sim.addParticle({0, 0, 0.5 + k}, 0.5, 1);
  sim.setWallProgram(WallProgram({{1e9, 0.1}}));
  ASSERT_TRUE(sim.step(50000));
  for (int k = 0; k < 3; ++k) {
    const Vec3 r = sim.particles().pos[k];
    EXPECT_EQ(r.x, 0.0);
    EXPECT_EQ(r.y, 0.0);
    EXPECT_EQ(norm(sim.particles().omega[k]), 0.0);
  }
  // Static: contact k from the top carries k mg, so the floor overlap is 3/k_n.
  EXPECT_NEAR(sim.particles().pos[0].z, 0.5 - 3 / kKn, 1e-8);
  EXPECT_NEAR(sim.observe().baseLoad, 3.0, 1e-6);
  const std::vector<ContactRecord> cs = sim.contacts();
  const SnapshotView v = makeSnapshotView(sim.particles(), cs, sim.config());
  const StressProfile sp = stressProfile(v, 0, 2.9);
  ASSERT_GE(sp.sigmaZZ.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isfinite(sp.sigmaZZ[k]));
    EXPECT_TRUE(std::isfinite(sp.sigmaRR[k]));
  }
  // Slab k holds grain k. A pair contact adds half of b_z F_z to each grain's slab, the floor
  // contact its whole b_z F_z (b = a): slab 0 gets 0.5 * 3 + 1/2 * 2, slab 1 gets 1/2 (2 + 1),
  // slab 2 gets 1/2 * 1; that is (2.5 - k) m g d over V = pi R^2 d.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sp.sigmaZZ[k] * M_PI * 9, 2.5 - k, 1e-3) << "slab " << k;
}

// ---- grains that start overlapping -------------------------------------------------------------

// The choice: a start with overlaps is refused, by requireNoOverlap, naming the pair (or the wall)
// and the overlap, rather than pushed apart by the springs.
TEST(InitialOverlap, CheckPassesABuiltSceneAndNamesTheWorstPair) {
  SceneConfig c;
  c.cylinderRadius = 3;
  Simulation sim(c);
  std::mt19937_64 rng(11);
  BaseSpec b;
  b.radius = 3;
  const int nBase = addRoughBase(sim, b, rng);
  addLatticeColumn(sim, 3, 3.0, 150, 1.1, rng);
  EXPECT_EQ(worstOverlap(sim.particles(), c).overlap, 0.0);
  EXPECT_NO_THROW(requireNoOverlap(sim.particles(), c));
  // Two grains 0.9 d apart, far above the column: a 10 % overlap.
  const size_t i = sim.addParticle({0, 0, 40}, 0.5, 1);
  const size_t j = sim.addParticle({0.9, 0, 40}, 0.5, 1);
  const WorstOverlap w = worstOverlap(sim.particles(), c);
  EXPECT_EQ(w.kind, ContactKind::Pair);
  EXPECT_EQ(w.id, static_cast<int64_t>(i));
  EXPECT_EQ(w.partnerId, static_cast<int64_t>(j));
  EXPECT_NEAR(w.overlap, 0.1, 1e-12);
  try {
    requireNoOverlap(sim.particles(), c, 0.01);
    ADD_FAILURE() << "an overlap of 0.1 d passed";
  } catch (const OverlapError& e) {
    std::printf("%s\n", e.what());
    const std::string want = "particles " + std::to_string(i) + " and " + std::to_string(j) + " overlap by 0.1 d";
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    EXPECT_NEAR(e.worst.overlap, 0.1, 1e-12);
  }
  // Base grains overlapping each other are never computed by the engine: not a refusal.
  Simulation base(c);
  base.addParticle({0, 0, 0.5}, 0.5, 1, true);
  base.addParticle({0.5, 0, 0.5}, 0.5, 1, true);
  EXPECT_EQ(worstOverlap(base.particles(), c).overlap, 0.0);
  // Walls: a grain 0.05 d into the side wall, another 0.2 d into the floor.
  Simulation walls(c);
  walls.addParticle({2.55, 0, 5}, 0.5, 1);
  EXPECT_NEAR(worstOverlap(walls.particles(), c).overlap, 0.05, 1e-12);
  EXPECT_EQ(worstOverlap(walls.particles(), c).kind, ContactKind::SideWall);
  walls.addParticle({0, 0, 0.3}, 0.5, 1);
  const WorstOverlap wf = worstOverlap(walls.particles(), c);
  EXPECT_EQ(wf.kind, ContactKind::Floor);
  EXPECT_EQ(wf.id, 1);
  EXPECT_NE(wf.describe().find("particle 1 overlaps the floor by 0.2 d"), std::string::npos) << wf.describe();
}

// What the raw engine does with a 10 % overlap: the spring energy E = 1/2 k_n delta^2 = 1000 m g d
// becomes speed, and no more: each grain leaves at most at sqrt(E/m) = 31.6 d/tau (all of it
// without damping, less with). A startling speed, but bounded and finite: no explosion. An
// overlap above max_overlap is refused by the engine on the first step.
TEST(InitialOverlap, RawEngineTurnsStoredEnergyIntoBoundedSpeed) {
  const double delta = 0.1, energy = 0.5 * kKn * delta * delta, vMax = std::sqrt(energy / 1.0);
  for (double gamma : {0.0, 50.0}) {
    SceneConfig c = freeSpace();
    c.contact.gamma_n = gamma;
    Simulation sim(c);
    sim.addParticle({-0.45, 0, 0}, 0.5, 1);
    sim.addParticle({0.45, 0, 0}, 0.5, 1);
    double fastest = 0;
    for (int k = 0; k < 200; ++k) {
      ASSERT_TRUE(sim.step(1));
      for (const Vec3& v : sim.particles().vel) fastest = std::max(fastest, norm(v));
    }
    std::printf("10 %% overlap, gamma_n = %g: fastest grain %.4f d/tau (bound %.4f)\n", gamma, fastest, vMax);
    EXPECT_LE(fastest, vMax * (1 + 1e-3));
    if (gamma == 0) EXPECT_GT(fastest, vMax * (1 - 1e-3));
    else EXPECT_LT(fastest, 0.95 * vMax);
    EXPECT_EQ(sim.contacts().size(), 0u);  // pushed apart
  }
  SceneConfig c = freeSpace();
  Simulation sim(c);
  sim.setMaxOverlapAllowed(0.05);
  sim.addParticle({-0.45, 0, 0}, 0.5, 1);
  sim.addParticle({0.45, 0, 0}, 0.5, 1);
  NumericalError err;
  EXPECT_FALSE(sim.step(1, &err));
  EXPECT_EQ(err.quantity, "overlap (d)");
  EXPECT_NEAR(err.value, 0.1, 0.01);
  // Two grains at the same point: overlap 1 d, refused by both.
  Simulation same(c);
  same.addParticle({0, 0, 0}, 0.5, 1);
  same.addParticle({0, 0, 0}, 0.5, 1);
  EXPECT_NEAR(worstOverlap(same.particles(), c).overlap, 1.0, 1e-12);
  EXPECT_FALSE(same.step(1, &err));
  EXPECT_GT(err.value, 0.9);
}

// ---- a single grain, an empty container -------------------------------------------------------

TEST(Degenerate, SingleGrainFallsBouncesAndRests) {
  SceneConfig c;
  c.cylinderRadius = 3;
  Simulation sim(c);
  sim.addParticle({0.3, -0.2, 1.5}, 0.5, 1);
  EXPECT_TRUE(settle(sim, 1e-12, 40.0));
  ASSERT_TRUE(sim.step(20000));  // KE 1e-12 still rings the floor force by 1e-3 mg: let it die
  EXPECT_EQ(sim.neighborEntries(), 0);
  const Observables o = sim.observe();
  EXPECT_EQ(o.mobileCount, 1);
  EXPECT_NEAR(o.baseLoad, 1.0, 1e-6);
  EXPECT_NEAR(sim.particles().pos[0].z, 0.5 - 1 / kKn, 1e-6);
  EXPECT_NEAR(o.maxOverlap, 1 / kKn, 1e-6);
  const std::vector<ContactRecord> cs = sim.contacts();
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].kind, ContactKind::Floor);
  const SnapshotView v = makeSnapshotView(sim.particles(), cs, sim.config());
  const Height h = pileHeight(v);
  EXPECT_EQ(h.count, 1);
  EXPECT_NEAR(h.z0, 1.0, 1e-4);
  EXPECT_NEAR(apparentMass(v).value, 1.0, 1e-6);
}

TEST(Degenerate, EmptyContainerStepsAndMeasuresNothing) {
  SceneConfig c;
  c.cylinderRadius = 3;
  Simulation sim(c);
  sim.setWallProgram(WallProgram({{1, 0.5}}));
  EXPECT_TRUE(sim.step(1000));
  EXPECT_NEAR(sim.time(), 0.1, 1e-12);
  const Observables o = sim.observe();
  EXPECT_EQ(o.mobileCount, 0);
  EXPECT_EQ(o.kineticTranslational, 0.0);
  EXPECT_EQ(o.baseLoad, 0.0);
  EXPECT_NEAR(o.wallDisplacement, 0.05, 1e-12);
  EXPECT_TRUE(sim.contacts().empty());
  EXPECT_EQ(sim.elasticEnergy(), 0.0);
  EXPECT_EQ(kineticEnergyPerParticle(sim), 0.0);
  EXPECT_TRUE(settle(sim, 1e-8, 1.0));
  EXPECT_EQ(worstOverlap(sim.particles(), c).overlap, 0.0);
  // Save and restore an empty state.
  Simulation copy(c);
  copy.loadState(sim.saveState());
  EXPECT_TRUE(copy.step(10));
  EXPECT_NEAR(copy.time(), sim.time() + 1e-3, 1e-12);
  // Only a base, no mobile grain: nothing moves, the pile has no height.
  std::mt19937_64 rng(5);
  BaseSpec b;
  b.radius = 3;
  Simulation base(c);
  ASSERT_GT(addRoughBase(base, b, rng), 10);
  const std::vector<Vec3> before = base.particles().pos;
  EXPECT_TRUE(base.step(1000));
  for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(norm(base.particles().pos[i] - before[i]), 0.0);
  EXPECT_EQ(base.observe().baseLoad, 0.0);
  const std::vector<ContactRecord> cs = base.contacts();
  EXPECT_TRUE(cs.empty());
  const SnapshotView v = makeSnapshotView(base.particles(), cs, c);
  EXPECT_EQ(pileHeight(v).count, 0);
  EXPECT_TRUE(std::isnan(pileHeight(v).z0));
}

// ---- a packing at rest stays at rest -----------------------------------------------------------

namespace {

// 100 grains on a rough base in R = 3 d, settled to 1e-8 m g d per grain, then 1e6 more steps
// (100 tau), with what the tests below bound.
struct Quiescence {
  double ke0, ke1, keMax;  // kinetic energy a grain: settled, after 1e6 steps, largest of 100 checks
  double maxDisp;          // largest displacement of a grain, d
  double e0, e1;           // total energy before and after
  int64_t rebuilds;        // neighbour-list rebuilds during the 1e6 steps
};

// A void function so that a step that fails stops the run (ASSERT); callers wrap it in
// ASSERT_NO_FATAL_FAILURE.
void restFor1e6Steps(uint64_t seed, Quiescence& q) {
  Simulation sim = settledColumn(100, 1e-8, seed);
  const std::vector<Vec3> start = sim.particles().pos;
  auto totalEnergy = [&] {
    const Observables o = sim.observe();
    return o.kineticTranslational + o.kineticRotational + sim.potentialEnergy() + sim.elasticEnergy();
  };
  q = Quiescence{};
  q.e0 = totalEnergy();
  q.ke0 = kineticEnergyPerParticle(sim);
  const int64_t rebuilds0 = sim.rebuildCount();
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(sim.step(10000));
    q.keMax = std::max(q.keMax, kineticEnergyPerParticle(sim));
  }
  for (size_t i = 0; i < start.size(); ++i) q.maxDisp = std::max(q.maxDisp, norm(sim.particles().pos[i] - start[i]));
  q.ke1 = kineticEnergyPerParticle(sim);
  q.e1 = totalEnergy();
  q.rebuilds = sim.rebuildCount() - rebuilds0;
  std::printf("quiescent (seed %llu): KE/grain %.3g -> %.3g (max %.3g), max displacement %.3g d, energy change "
              "%.3g mgd, rebuilds %lld\n",
              static_cast<unsigned long long>(seed), q.ke0, q.ke1, q.keMax, q.maxDisp, q.e1 - q.e0,
              static_cast<long long>(q.rebuilds));
}

}  // namespace

// One packing (seed 21): nothing may creep, re-excite or drift. The neighbour list is never
// rebuilt (no grain moves half the skin), the kinetic energy only falls, and the total energy
// cannot grow.
TEST(Quiescent, RestingPackingStaysAtRestFor1e6Steps) {
  Quiescence q;
  ASSERT_NO_FATAL_FAILURE(restFor1e6Steps(21, q));
  EXPECT_LE(q.ke0, 1e-8);
  EXPECT_LE(q.keMax, q.ke0);
  EXPECT_LT(q.ke1, 1e-16);
  EXPECT_LT(q.maxDisp, 1e-4);
  EXPECT_EQ(q.rebuilds, 0);
  EXPECT_LT(q.e1 - q.e0, 1e-9 * std::fabs(q.e0));
}

// The same of other packings, with bounds that hold for any: the test above is one
// realisation, not a law. A settled packing is not a static one. On 27 packings (seeds 1 to 27,
// 2026-12-19) a grain near its Coulomb limit slipped in one (seed 22: the kinetic energy rose
// from 8.4e-9 to 1.7e-8 before it decayed, and the total energy, the integrator's error
// included, stood 9.7e-7 mgd above its start for a while), creep reached 1.2e-4 d in another
// (11), and the kinetic energy after 1e6 steps lay between 1e-23 and 2.5e-12 (25); 7 of the 27
// fail the bounds above. The bounds here: no list rebuild, no energy gained from start to end,
// the kinetic energy within ten times the settle threshold throughout and two orders below it
// at the end, creep under 1e-3 d. All 27 meet them, by factors of 5.8 (seed 22's peak), 40
// (seed 25's end) and 8 (seed 11's creep). The seeds are the three closest to them. The test
// above stays as it was: the engine's targets ask that the physics tests pass unchanged.
class QuiescentPackings : public ::testing::TestWithParam<uint64_t> {};

TEST_P(QuiescentPackings, StayAtRestFor1e6StepsWithinBoundsThatHoldFor27) {
  Quiescence q;
  ASSERT_NO_FATAL_FAILURE(restFor1e6Steps(GetParam(), q));
  EXPECT_LE(q.ke0, 1e-8);
  EXPECT_EQ(q.rebuilds, 0);
  EXPECT_LT(q.e1 - q.e0, 1e-9 * std::fabs(q.e0));
  EXPECT_LT(q.keMax, 1e-7);
  EXPECT_LT(q.ke1, 1e-10);
  EXPECT_LT(q.maxDisp, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Seeds, QuiescentPackings, ::testing::Values(11u, 22u, 25u));
