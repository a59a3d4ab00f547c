// Head-on collisions against the closed-form damped oscillator (docs/physics.md, "Closed-form checks").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "free_space.h"
#include "silodem/engine/simulation.h"

using namespace silodem;

namespace {

struct Bounce {
  double restitution;
  double contactTime;
};

using silodem::testing::freeSpace;

// Two equal spheres approaching along x at relative speed v0.
// `phase` in [0, 1) shifts where within a step the surfaces first touch.
Bounce pairBounce(double dt, double v0 = 1.0, double phase = 0) {
  Simulation sim(freeSpace(dt));
  const double gap = 0.01 + 0.5 * phase * v0 * dt;
  sim.addParticle({-0.5 - gap, 0, 0}, 0.5, 1, false, {0.5 * v0, 0, 0});
  sim.addParticle({0.5 + gap, 0, 0}, 0.5, 1, false, {-0.5 * v0, 0, 0});
  int inContact = 0;
  for (int k = 0; k < 100000; ++k) {
    sim.step(1);
    const auto& p = sim.particles();
    const double gap = std::fabs(p.pos[1].x - p.pos[0].x) - 1.0;
    if (gap < 0) ++inContact;
    else if (inContact > 0) break;
  }
  const auto& p = sim.particles();
  return {(p.vel[1].x - p.vel[0].x) / v0, inContact * dt};
}

// A sphere moving radially into the side wall at speed v0.
Bounce wallBounce(double dt, double v0 = 1.0, double phase = 0) {
  SceneConfig c = freeSpace(dt);
  c.cylinderRadius = 5;
  Simulation sim(c);
  sim.addParticle({5 - 0.5 - 0.01 - phase * v0 * dt, 0, 0}, 0.5, 1, false, {v0, 0, 0});
  int inContact = 0;
  for (int k = 0; k < 100000; ++k) {
    sim.step(1);
    const double gap = 5 - (sim.particles().pos[0].x + 0.5);
    if (gap < 0) ++inContact;
    else if (inContact > 0) break;
  }
  return {-sim.particles().vel[0].x / v0, inContact * dt};
}

double analyticRestitution(double meff) {
  const double kn = 2e5, gn = 50;
  const double omega = std::sqrt(kn / meff - gn * gn / 4);
  return std::exp(-gn * M_PI / omega / 2);
}

// A single impact's restitution depends on where within a step the surfaces meet (by up to
// +-0.003 at dt = 1e-4): the first and last steps of the contact are partial. Impacts are
// therefore sampled over kPhases evenly spaced phases; the mean is the restitution, the RMS
// deviation from the closed form the error at that dt.
constexpr int kPhases = 16;

struct PhaseStats {
  double meanRestitution, rmsError, maxError, meanContactTime;
};

template <class F>
PhaseStats overPhases(F bounce, double exact) {
  PhaseStats s{0, 0, 0, 0};
  for (int k = 0; k < kPhases; ++k) {
    const Bounce b = bounce((k + 0.5) / kPhases);
    s.meanRestitution += b.restitution / kPhases;
    s.meanContactTime += b.contactTime / kPhases;
    s.rmsError += (b.restitution - exact) * (b.restitution - exact) / kPhases;
    s.maxError = std::max(s.maxError, std::fabs(b.restitution - exact));
  }
  s.rmsError = std::sqrt(s.rmsError);
  return s;
}

}  // namespace

TEST(Collision, PairRestitutionAndContactTimeMatchPaper) {
  EXPECT_NEAR(analyticRestitution(0.5), 0.883, 0.0005);
  const PhaseStats s = overPhases([](double ph) { return pairBounce(1e-4, 1.0, ph); }, analyticRestitution(0.5));
  EXPECT_NEAR(s.meanRestitution, 0.883, 0.002);
  EXPECT_LT(s.maxError, 0.004);
  EXPECT_NEAR(s.meanContactTime, 4.97e-3, 0.02 * 4.97e-3);
}

TEST(Collision, WallRestitutionMatchesInfiniteMassPartner) {
  EXPECT_NEAR(analyticRestitution(1.0), 0.839, 0.0005);
  const PhaseStats s = overPhases([](double ph) { return wallBounce(1e-4, 1.0, ph); }, analyticRestitution(1.0));
  EXPECT_NEAR(s.meanRestitution, 0.839, 0.002);
  const double omega = std::sqrt(2e5 - 625.0);
  EXPECT_NEAR(s.meanContactTime, M_PI / omega, 0.02 * M_PI / omega);
}

TEST(Collision, RestitutionErrorShrinksWithTimestep) {
  const double exact = analyticRestitution(0.5);
  double previous = 1e9;
  for (double dt : {4e-4, 2e-4, 1e-4, 5e-5}) {
    const PhaseStats s = overPhases([dt](double ph) { return pairBounce(dt, 1.0, ph); }, exact);
    std::printf("dt %g: restitution %.5f, rms error %.3g, max error %.3g\n", dt, s.meanRestitution,
                s.rmsError, s.maxError);
    EXPECT_LT(s.rmsError, 0.75 * previous) << "dt = " << dt;  // roughly first order in dt
    previous = s.rmsError;
  }
  EXPECT_LT(previous, 2e-3);
}

TEST(Collision, RestitutionIndependentOfImpactSpeedForHooke) {
  EXPECT_NEAR(pairBounce(1e-4, 0.1).restitution, pairBounce(1e-4, 3.0).restitution, 0.002);
}
