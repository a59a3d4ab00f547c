// Coulomb friction: sliding contacts sit exactly at F_t = mu F_n; below the threshold the
// contact sticks and a sphere rolls with the closed-form friction (2/7) m g_t.
#include <gtest/gtest.h>

#include <cmath>

#include "silodem/engine/simulation.h"

using namespace silodem;

namespace {

struct FrictionStats {
  double meanTangential;  // mean tangential force component along the slope, averaged over time
  double meanNormal;
  double maxRatioError;   // max | |F_t| - mu |F_n| | / (mu |F_n|) over the sampled steps
  double minRatio;        // min |F_t| / (mu |F_n|)
  double maxRatio;
};

// Runs a single sphere touching one wall (floor or side) under tilted gravity and samples the
// force of that contact after a transient.
FrictionStats sample(SceneConfig c, Vec3 start, ContactKind kind, Vec3 slope, double mu,
                     double wallSpeed = 0) {
  Simulation sim(c);
  // Start co-moving with the wall: in the wall's frame the scene is then the floor's.
  sim.addParticle(start, 0.5, 1, false, {0, 0, wallSpeed});
  if (wallSpeed != 0) sim.setWallProgram(WallProgram({{1e9, wallSpeed}}));
  sim.step(20000);  // 2 tau: settles the normal oscillation
  FrictionStats s{0, 0, 0, 1e9, 0};
  const int samples = 20000;
  int seen = 0;
  for (int k = 0; k < samples; ++k) {
    sim.step(1);
    for (const ContactRecord& r : sim.contacts()) {
      if (r.kind != kind) continue;
      ++seen;
      s.meanTangential += dot(r.force, slope);
      s.meanNormal += r.fn;
      const double ratio = r.ft / (mu * r.fn);
      s.maxRatioError = std::max(s.maxRatioError, std::fabs(ratio - 1));
      s.minRatio = std::min(s.minRatio, ratio);
      s.maxRatio = std::max(s.maxRatio, ratio);
    }
  }
  EXPECT_EQ(seen, samples) << "the sphere lost contact";
  s.meanTangential /= seen;
  s.meanNormal /= seen;
  return s;
}

SceneConfig floorScene(double tanTheta) {
  SceneConfig c;
  c.cylinderRadius = 0;
  const double th = std::atan(tanTheta);
  c.gravity = {std::sin(th), 0, -std::cos(th)};
  return c;
}

SceneConfig wallScene(double gt_over_gn) {
  SceneConfig c;
  c.cylinderRadius = 5;
  c.hasFloor = false;
  const double th = std::atan(gt_over_gn);
  c.gravity = {std::cos(th), 0, -std::sin(th)};  // presses the sphere onto the wall at +x
  return c;
}

}  // namespace

TEST(Friction, SphereSlidingOnFloorHasCoulombForce) {
  // tan(theta) = 3 > (7/2) mu: no rolling solution, the contact must slide.
  const FrictionStats s = sample(floorScene(3.0), {0, 0, 0.5}, ContactKind::Floor, {-1, 0, 0}, 0.5);
  EXPECT_LT(s.maxRatioError, 1e-9);
  EXPECT_NEAR(s.meanNormal, std::cos(std::atan(3.0)), 1e-3);
}

TEST(Friction, SphereBelowThresholdSticksAndRolls) {
  // tan(theta) = 0.5 < (7/2) mu: rolling without slip needs F_t = (2/7) m g sin(theta).
  const double th = std::atan(0.5);
  const FrictionStats s = sample(floorScene(0.5), {0, 0, 0.5}, ContactKind::Floor, {-1, 0, 0}, 0.5);
  EXPECT_LT(s.maxRatio, 0.99);
  EXPECT_NEAR(s.meanTangential, 2.0 / 7.0 * std::sin(th), 0.01 * std::sin(th));
}

TEST(Friction, SphereOnMovingSideWallSlidesAtCoulombLimit) {
  const FrictionStats s = sample(wallScene(3.0), {4.5, 0, 0}, ContactKind::SideWall, {0, 0, 1}, 0.5, 0.1);
  EXPECT_LT(s.maxRatioError, 1e-9);
  EXPECT_NEAR(s.meanNormal, std::cos(std::atan(3.0)), 1e-3);
}

TEST(Friction, SphereOnMovingSideWallBelowThresholdSticks) {
  // In the frame of the wall (constant speed) this is the rolling sphere again.
  const double th = std::atan(0.5);
  const FrictionStats s = sample(wallScene(0.5), {4.5, 0, 0}, ContactKind::SideWall, {0, 0, 1}, 0.5, 0.1);
  EXPECT_LT(s.maxRatio, 0.99);
  EXPECT_NEAR(s.meanTangential, 2.0 / 7.0 * std::sin(th), 0.01 * std::sin(th));
}
