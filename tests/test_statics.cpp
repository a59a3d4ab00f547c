// Force balance at rest: with a frictionless side wall the base carries the whole weight.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "silodem/engine/simulation.h"
#include "silodem/studies/scenes.h"

using namespace silodem;

namespace {

Observables averaged(Simulation& sim) {
  Observables mean = sim.observe();
  mean.baseLoad = mean.sideWallLoad = 0;
  const int samples = 400;
  for (int k = 0; k < samples; ++k) {
    sim.step(50);
    const Observables o = sim.observe();
    mean.baseLoad += o.baseLoad / samples;
    mean.sideWallLoad += o.sideWallLoad / samples;
  }
  return mean;
}

}  // namespace

TEST(Statics, FrictionlessWallPutsWholeWeightOnBase) {
  SceneConfig c;
  c.cylinderRadius = 3;
  c.contact.mu_wall = 0;
  Simulation sim = studies::baseAndColumn(c, 250, 3);
  ASSERT_GT(sim.particles().size(), 270u);  // the base is there
  ASSERT_TRUE(studies::settle(sim, 1e-8, 60.0));
  // A quiescent packing still rings faintly in its slow collective modes, which makes the
  // instantaneous load wobble by ~1 %; the time average over many periods is the static load.
  const Observables o = averaged(sim);
  EXPECT_EQ(o.mobileCount, 250);
  EXPECT_NEAR(o.baseLoad / o.mobileMass, 1.0, 0.005);
  EXPECT_NEAR(o.sideWallLoad, 0.0, 1e-9);
}

TEST(Statics, FrictionalWallCarriesPartOfTheWeight) {
  SceneConfig c;
  c.cylinderRadius = 3;
  Simulation sim = studies::baseAndColumn(c, 250, 3);
  ASSERT_TRUE(studies::settle(sim, 1e-8, 60.0));
  const Observables o = averaged(sim);
  // Wall and base together still balance gravity exactly.
  EXPECT_NEAR((o.baseLoad + o.sideWallLoad) / o.mobileMass, 1.0, 0.005);
  // How much the wall carries depends on the history of the fill (a dropped lattice, not a
  // pour); that it carries some shows wall friction is in play.
  EXPECT_GT(std::fabs(o.sideWallLoad / o.mobileMass), 1e-3);
}
