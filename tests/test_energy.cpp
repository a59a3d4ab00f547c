// Conservation and closed-form motion: free fall is exact under velocity Verlet, and with no
// dissipation (gamma_n = 0, mu = 0) total energy stays within a bound set by (omega dt)^2.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "silodem/engine/simulation.h"
#include "silodem/studies/scenes.h"

using namespace silodem;

TEST(Energy, FreeFallMatchesAnalyticTrajectory) {
  SceneConfig c;
  c.cylinderRadius = 0;
  c.hasFloor = false;
  Simulation sim(c);
  sim.addParticle({0, 0, 100}, 0.5, 1, false, {0.3, 0, 2});
  sim.step(50000);
  const double t = sim.time();
  const Vec3 r = sim.particles().pos[0];
  EXPECT_NEAR(t, 5.0, 1e-9);
  EXPECT_NEAR(r.z, 100 + 2 * t - 0.5 * t * t, 1e-8);
  EXPECT_NEAR(r.x, 0.3 * t, 1e-10);
  EXPECT_NEAR(sim.particles().vel[0].z, 2 - t, 1e-10);
}

TEST(Energy, ConservedWithoutDissipationOver1e5Steps) {
  SceneConfig c;
  c.cylinderRadius = 3;
  c.contact.gamma_n = 0;
  c.contact.mu = 0;
  c.contact.mu_wall = 0;
  Simulation sim(c);
  std::mt19937_64 rng(7);
  studies::addLatticeColumn(sim, 3, 2.0, 60, 1.2, rng);
  auto total = [&] {
    const Observables o = sim.observe();
    return o.kineticTranslational + o.kineticRotational + sim.potentialEnergy() + sim.elasticEnergy();
  };
  const double e0 = total();
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(sim.step(1000));
    worst = std::max(worst, std::fabs(total() - e0));
  }
  // Energy scale: the grains fall ~ a few d, so the kinetic energy in play is ~ N m g d = 60.
  // Velocity Verlet's shadow-energy error in a Hookean contact is ~ (omega_0 dt)^2 / 8 of the
  // contact energy, 5e-4 here; the bound leaves a factor of a few for the many collisions.
  EXPECT_LT(worst / 60.0, 2e-3);
}
