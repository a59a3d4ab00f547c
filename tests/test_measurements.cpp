// Measurements on hand-made states whose answers follow from statics or geometry: columns
// and lattices resting under gravity, a chain pressed between the side walls, contacts with
// chosen zeta, and displacements chosen per particle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "silodem/studies/coarse_grain.h"
#include "silodem/studies/grain_stress.h"
#include "silodem/studies/measurements.h"

using namespace silodem;
using namespace silodem::studies;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kA = 0.5;  // radius of a d = 1 grain
constexpr double kM = 1;    // mass of a grain
constexpr double kG = 1;

// Owns what a SnapshotView points at.
struct Scene {
  std::vector<Vec3> pos, vel;
  std::vector<double> radius, mass;
  std::vector<uint8_t> immobile;
  std::vector<int64_t> id;
  std::vector<ContactRecord> contacts;
  double R = 5, mu = 0.5, muWall = 0.5, floorZ = 0;

  int add(Vec3 p, bool fixed = false, Vec3 v = {}) {
    pos.push_back(p);
    vel.push_back(v);
    radius.push_back(kA);
    mass.push_back(kM);
    immobile.push_back(fixed ? 1 : 0);
    id.push_back(static_cast<int64_t>(id.size()) + 100);  // ids differ from indices
    return static_cast<int>(pos.size()) - 1;
  }
  // Pair contact with the force on i; fn is its component along the line of centres.
  void pair(int i, int j, Vec3 forceOnI, double ft = 0, double fn = -1) {
    Vec3 b = pos[i] - pos[j];
    double n = fn >= 0 ? fn : std::abs(dot(forceOnI, b)) / norm(b);
    contacts.push_back({ContactKind::Pair, i, j, b, forceOnI, n, ft, 0.0});
  }
  void wall(ContactKind kind, int i, Vec3 branch, Vec3 force, double fn, double ft = 0) {
    contacts.push_back({kind, i, -1, branch, force, fn, ft, 0.0});
  }
  SnapshotView view() const {
    return SnapshotView{pos, vel, radius, mass, immobile, id, contacts, R, mu, muWall, floorZ};
  }
};

double slabVolume(double R, double h) { return kPi * R * R * h; }

// n grains stacked on the axis, resting on the floor; each contact carries the weight of the
// grains above it.
void stackColumn(Scene& s, int n) {
  for (int k = 0; k < n; ++k) {
    int i = s.add({0, 0, kA + k});
    if (k == 0)
      s.wall(ContactKind::Floor, i, {0, 0, kA}, {0, 0, n * kM * kG}, n * kM * kG);
    else
      s.pair(i, i - 1, {0, 0, (n - k) * kM * kG});
  }
}

// A simple cubic lattice (spacing d, so neighbours touch) of `layers` layers filling the
// cylinder, centres at z = floorZ + 0.5 + k; with `baseLayer` the bottom layer is immobile.
// Vertical contacts carry the weight of the grains above, as statics demands for a lattice
// where only vertical contacts are loaded. Returns the column count.
int buildLattice(Scene& s, int layers, bool baseLayer) {
  std::vector<std::pair<int, int>> columns;
  int span = static_cast<int>(std::ceil(s.R));
  for (int x = -span; x <= span; ++x)
    for (int y = -span; y <= span; ++y)
      if (std::hypot(x, y) + kA <= s.R) columns.push_back({x, y});
  for (auto [x, y] : columns) {
    int below = -1;
    for (int k = 0; k < layers; ++k) {
      bool fixed = baseLayer && k == 0;
      int i = s.add({double(x), double(y), s.floorZ + kA + k}, fixed);
      if (below >= 0) {
        int mobileAbove = layers - k;  // i and everything above it
        s.pair(i, below, {0, 0, mobileAbove * kM * kG});
      } else if (!fixed) {
        s.wall(ContactKind::Floor, i, {0, 0, kA}, {0, 0, layers * kM * kG}, layers * kM * kG);
      }
      below = i;
    }
  }
  return static_cast<int>(columns.size());
}

}  // namespace

// ---- view -------------------------------------------------------------------------------

TEST(SnapshotView, ValidateNamesTheBadArray) {
  Scene s;
  s.add({0, 0, 1});
  s.add({0, 0, 2});
  s.mass.pop_back();
  try {
    validate(s.view());
    FAIL() << "mismatched mass array accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  s.mass.push_back(kM);
  s.pair(1, 0, {0, 0, 1});
  s.contacts.back().j = 7;
  EXPECT_THROW(validate(s.view()), std::invalid_argument);
}

TEST(SnapshotView, MadeFromEngineArrays) {
  ParticleArrays p;
  p.pos = {{1, 2, 3}};
  p.vel = {{0, 0, -1}};
  p.radius = {0.5};
  p.mass = {1};
  p.immobile = {0};
  p.id = {9};
  SceneConfig c;
  c.cylinderRadius = 7;
  c.contact.mu = 0.3;
  c.contact.mu_wall = 0.2;
  c.floorZ = -1;
  std::vector<ContactRecord> contacts;
  SnapshotView v = makeSnapshotView(p, contacts, c);
  EXPECT_EQ(&v.pos, &p.pos);
  EXPECT_EQ(v.cylinderRadius, 7);
  EXPECT_EQ(v.mu, 0.3);
  EXPECT_EQ(v.muWall, 0.2);
  EXPECT_EQ(v.floorZ, -1);
}

// ---- height -----------------------------------------------------------------------------

TEST(Height, LatticeTopIsTopCentrePlusRadius) {
  Scene s;
  const int layers = 12;
  int columns = buildLattice(s, layers, true);
  Height h = pileHeight(s.view());
  const double topCentre = s.floorZ + kA + (layers - 1);
  ASSERT_LE(h.count, columns) << "the averaged set must fit in the top layer for this check";
  EXPECT_NEAR(h.z0, topCentre + kA, 1e-12);
  EXPECT_FALSE(h.definition.empty());
}

TEST(Height, OnePerchedGrainMovesItByItsShareOnly) {
  Scene s;
  buildLattice(s, 12, true);
  Height before = pileHeight(s.view());
  const double perchedZ = before.z0 + 5;
  s.add({0, 0, perchedZ});
  Height after = pileHeight(s.view());
  // The perched grain replaces one top-layer grain in the average of `count`.
  double expected = before.z0 + ((perchedZ + kA) - before.z0) / after.count;
  EXPECT_EQ(after.count, before.count);
  EXPECT_NEAR(after.z0, expected, 1e-12);
}

TEST(Height, FewerGrainsThanMinCountUsesAll) {
  Scene s;
  s.add({0, 0, 1});
  s.add({1, 0, 2});
  s.add({0, 0, 0.5}, true);
  Height h = pileHeight(s.view());
  EXPECT_EQ(h.count, 2);
  EXPECT_NEAR(h.z0, (1 + 2) / 2.0 + kA, 1e-12);
}

TEST(Height, BaseTopIsHighestImmobilePoint) {
  Scene s;
  s.add({0, 0, 0.5}, true);
  s.add({1, 0, 1.2}, true);
  s.add({2, 0, 5});
  EXPECT_DOUBLE_EQ(baseTop(s.view()), 1.2 + kA);
  Scene none;
  none.floorZ = -3;
  none.add({0, 0, 1});
  EXPECT_DOUBLE_EQ(baseTop(none.view()), -3);
}

// ---- packing fraction -------------------------------------------------------------------

TEST(SphereVolume, CapsAndPlanesAreExact) {
  const double a = 0.5, whole = 4.0 / 3.0 * kPi * a * a * a;
  Region big{100, -100, 100};
  EXPECT_NEAR(sphereVolumeInRegion({1, 2, 3}, a, big), whole, 1e-14);
  Region halfBelow{100, -100, 3};
  EXPECT_NEAR(sphereVolumeInRegion({1, 2, 3}, a, halfBelow), whole / 2, 1e-14);
  // Two slabs that split the sphere add up to it.
  Region lower{100, -100, 3.17}, upper{100, 3.17, 100};
  EXPECT_NEAR(sphereVolumeInRegion({0, 0, 3}, a, lower) + sphereVolumeInRegion({0, 0, 3}, a, upper),
              whole, 1e-14);
  // A cap of height h has volume pi h^2 (3a - h) / 3.
  const double hcap = 0.2;
  Region cap{100, 3 + a - hcap, 100};
  EXPECT_NEAR(sphereVolumeInRegion({0, 0, 3}, a, cap), kPi * hcap * hcap * (3 * a - hcap) / 3,
              1e-14);
}

TEST(SphereVolume, CentreOnAWideCylinderWallIsHalfLessTheCurvature) {
  // A sphere centred on the wall of a cylinder with R >> a: half of it inside, less the sliver
  // between the tangent plane and the curved wall, which bows in by y^2 / 2R:
  // integral over the disk of y^2 / 2R = pi a^4 / (8 R). The next order is a^5 / R^2.
  const double a = 0.5, R = 1e5;
  Region region{R, -10, 10};
  const double expected = 2.0 / 3.0 * kPi * a * a * a - kPi * std::pow(a, 4) / (8 * R);
  EXPECT_NEAR(sphereVolumeInRegion({R, 0, 0}, a, region), expected, 1e-11);
  // Rotating the centre about the axis changes nothing, up to the rounding of its distance
  // from the axis (~1e-11 d at R = 1e5, times the cross-section pi a^2).
  EXPECT_NEAR(sphereVolumeInRegion({R / std::sqrt(2.0), R / std::sqrt(2.0), 0}, a, region),
              expected, 1e-10);
}

TEST(SphereVolume, CurvedCutMatchesMonteCarlo) {
  // Sphere cut by a narrow cylinder and a plane at once; 2e6 samples give about 0.1 %
  // statistical error on the inside fraction.
  const double a = 0.5;
  const Vec3 c{2.8, 0.4, 1.1};
  const Region region{3.0, 1.0, 5.0};
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-a, a);
  int64_t inBall = 0, inBoth = 0;
  for (int k = 0; k < 2000000; ++k) {
    Vec3 d{u(rng), u(rng), u(rng)};
    if (norm2(d) > a * a) continue;
    ++inBall;
    Vec3 p = c + d;
    if (std::hypot(p.x, p.y) < region.rMax && p.z >= region.zMin && p.z <= region.zMax) ++inBoth;
  }
  double frac = double(inBoth) / inBall;
  double err = std::sqrt(frac * (1 - frac) / inBall);
  double whole = 4.0 / 3.0 * kPi * a * a * a;
  EXPECT_NEAR(sphereVolumeInRegion(c, a, region) / whole, frac, 4 * err);
}

TEST(PackingFraction, SimpleCubicLatticeIsPiOverSix) {
  Scene s;
  s.R = 10.5;
  buildLattice(s, 30, true);
  double top = baseTop(s.view());
  double z0 = pileHeight(s.view()).z0;
  PackingFraction pf = packingFraction(s.view(), top, z0);
  EXPECT_DOUBLE_EQ(pf.region.rMax, s.R - 1);
  EXPECT_DOUBLE_EQ(pf.region.zMin, top + 2);
  EXPECT_DOUBLE_EQ(pf.region.zMax, z0 - 3);
  // The region spans whole lattice periods in z; what remains is the circle's cut through the
  // square lattice, well under 1 % for a 9.5 d radius.
  EXPECT_NEAR(pf.phi, kPi / 6, 0.01 * kPi / 6);
  EXPECT_NEAR(pf.materialDensity, kM / (kPi / 6), 1e-12);
  EXPECT_NEAR(pf.density, pf.phi * kM / (kPi / 6), 1e-12);
  EXPECT_GT(pf.particles, 0);
}

TEST(PackingFraction, EmptyRegionGivesNaN) {
  Scene s;
  buildLattice(s, 4, true);
  PackingFraction pf = packingFraction(s.view(), baseTop(s.view()), 2.0);
  EXPECT_TRUE(std::isnan(pf.phi));
}

// ---- stress -----------------------------------------------------------------------------

TEST(Stress, ColumnOnTheFloorCarriesTheWeightAboveEachCentre) {
  // N grains stacked on the axis, resting on the floor; each contact carries the weight of
  // the grains above it. The slab around grain k then holds the weight above its centre:
  // the grains above plus half of itself.
  Scene s;
  const int n = 8;
  stackColumn(s, n);
  const double h = 1;
  StressProfile p = stressProfile(s.view(), s.floorZ, s.floorZ + n, {h});
  ASSERT_GE(p.z.size(), static_cast<size_t>(n));
  const double area = kPi * s.R * s.R;
  for (int k = 0; k < n; ++k) {
    double weightAboveCentre = ((n - 1 - k) + 0.5) * kM * kG;
    EXPECT_NEAR(p.sigmaZZ[k], weightAboveCentre / area, 1e-12) << "slab " << k;
    EXPECT_NEAR(p.sigmaRR[k], 0, 1e-15);
    EXPECT_EQ(p.count[k], 1);
    EXPECT_GT(p.sigmaZZ[k], 0) << "compressive must be positive";
  }
  EXPECT_DOUBLE_EQ(p.z[0], s.floorZ + h / 2);
  EXPECT_EQ(p.method, "virial-slab");
}

TEST(Stress, LatticeOnARoughBaseIsHydrostatic) {
  // A simple cubic lattice on an immobile layer: in every slab above the base,
  // sigma_zz = (grains per layer) m g (layers above the centre + 1/2) / (pi R^2) = rho g depth.
  Scene s;
  const int layers = 10;
  int columns = buildLattice(s, layers, true);
  double top = baseTop(s.view());
  StressProfile p = stressProfile(s.view(), top, s.floorZ + layers, {1.0});
  const double area = kPi * s.R * s.R;
  for (size_t k = 0; k < p.z.size(); ++k) {
    int layer = static_cast<int>(std::floor(p.z[k] - s.floorZ));  // mobile layers 1..layers-1
    if (layer >= layers) {
      EXPECT_EQ(p.count[k], 0);
      continue;
    }
    double above = (layers - 1 - layer) + 0.5;
    EXPECT_NEAR(p.sigmaZZ[k], columns * above * kM * kG / area, 1e-12) << "z = " << p.z[k];
    EXPECT_EQ(p.belowBaseTop[k], 0);
  }
}

TEST(Stress, SlabsBelowTheBaseTopAreFlagged) {
  Scene s;
  buildLattice(s, 5, true);
  StressProfile p = stressProfile(s.view(), s.floorZ, s.floorZ + 5, {1.0});
  EXPECT_EQ(p.belowBaseTop[0], 1);
  EXPECT_EQ(p.belowBaseTop[1], 0);
}

TEST(Stress, KineticTermIsMassTimesVelocitySquared) {
  Scene s;
  s.add({1, 0, 2.5}, false, {2, 0, 3});      // e_r = x: v_r = 2
  s.add({0, -2, 2.5}, false, {0, 1, -1});    // e_r = -y: v_r = -1
  s.add({0, 0, 2.5}, false, {1, 1, 0});      // on the axis: mean of vx^2 and vy^2
  s.mass = {1.5, 2.0, 1.0};
  const double h = 1;
  StressProfile p = stressProfile(s.view(), 2, 3, {h});
  const double v = slabVolume(s.R, h);
  EXPECT_NEAR(p.sigmaZZ[0], (1.5 * 9 + 2.0 * 1) / v, 1e-14);
  EXPECT_NEAR(p.sigmaRR[0], (1.5 * 4 + 2.0 * 1 + 1.0 * (1 + 1) / 2) / v, 1e-14);
}

TEST(Stress, DiametricalChainBetweenTheWallsLoadsSigmaRR) {
  // Grains touching along a diameter, squeezed by force P between the two side-wall
  // contacts. The radial virial of the slab is the transmitted force times the wall-to-wall
  // length: sigma_rr V = P 2R (pair halves plus the walls' full lever arms), sigma_zz = 0.
  Scene s;
  s.R = 5;
  const double P = 3.5;
  const int n = static_cast<int>(2 * s.R);  // grains of d = 1 fill the diameter exactly
  for (int k = 0; k < n; ++k) {
    int i = s.add({-s.R + kA + k, 0, 7.5});
    if (k > 0) s.pair(i, i - 1, {P, 0, 0});  // pushed away from its left neighbour
  }
  s.wall(ContactKind::SideWall, 0, {kA, 0, 0}, {P, 0, 0}, P);            // left wall
  s.wall(ContactKind::SideWall, n - 1, {-kA, 0, 0}, {-P, 0, 0}, P);      // right wall
  const double h = 1;
  StressProfile p = stressProfile(s.view(), 7, 8, {h});
  EXPECT_NEAR(p.sigmaRR[0], P * 2 * s.R / slabVolume(s.R, h), 1e-12);
  EXPECT_NEAR(p.sigmaZZ[0], 0, 1e-15);
}

TEST(Stress, PairRecordOrientationDoesNotMatter) {
  // The engine lists a pair once, as (i, j) or (j, i): b and F both flip, the stress must not.
  auto build = [](bool upperFirst) {
    Scene s;
    int lo = s.add({0.3, 0.2, 1.5});
    int hi = s.add({0.3, 0.7, 2.4});
    Vec3 onHi{0.2, 0.9, 1.7};
    if (upperFirst)
      s.pair(hi, lo, onHi);
    else
      s.pair(lo, hi, -onHi);
    return s;
  };
  Scene a = build(true), b = build(false);
  StressProfile pa = stressProfile(a.view(), 1, 3, {1.0});
  StressProfile pb = stressProfile(b.view(), 1, 3, {1.0});
  for (size_t k = 0; k < pa.z.size(); ++k) {
    EXPECT_DOUBLE_EQ(pa.sigmaZZ[k], pb.sigmaZZ[k]);
    EXPECT_DOUBLE_EQ(pa.sigmaRR[k], pb.sigmaRR[k]);
  }
  // The two grains are in different slabs: each takes half of b_z F_z.
  const double bz = 2.4 - 1.5, fz = 1.7, v = slabVolume(a.R, 1);
  EXPECT_NEAR(pa.sigmaZZ[0], 0.5 * bz * fz / v, 1e-14);
  EXPECT_NEAR(pa.sigmaZZ[1], 0.5 * bz * fz / v, 1e-14);
}

TEST(Stress, SlabThicknessDoesNotChangeTheTotalVirial) {
  // sum_k sigma_k V_k is the virial of the whole column whatever the slab thickness.
  Scene s;
  buildLattice(s, 9, true);
  double top = baseTop(s.view());
  auto total = [&](double h) {
    StressProfile p = stressProfile(s.view(), top, s.floorZ + 9, {h});
    double sum = 0;
    for (double v : p.sigmaZZ) sum += v * slabVolume(s.R, h);
    return sum;
  };
  EXPECT_NEAR(total(1.0), total(2.0), 1e-9 * total(1.0));
  EXPECT_NEAR(total(1.0), total(0.3), 1e-9 * total(1.0));
}

TEST(Stress, BadSlabThicknessThrows) {
  Scene s;
  s.add({0, 0, 1});
  EXPECT_THROW(stressProfile(s.view(), 0, 5, {0.0}), std::invalid_argument);
  EXPECT_THROW(stressProfile(s.view(), 5, 0, {1.0}), std::invalid_argument);
}

TEST(Saturation, MeanOfTheDeepThirdAboveTheBase) {
  StressProfile p;
  p.slabThickness = 1;
  const double base = 2, z0 = 62;
  for (int k = 0; k < 60; ++k) {
    p.z.push_back(base + k + 0.5);
    // Saturated (with a ripple) in the deep part, hydrostatic-like above it.
    double depth = z0 - p.z.back();
    p.sigmaZZ.push_back(depth > 35 ? 10 + (k % 2 ? 0.5 : -0.5) : depth * 0.2);
    p.belowBaseTop.push_back(0);
  }
  p.sigmaZZ[0] = 1000;  // inside the excluded base region
  SaturationStress sat = saturationStress(p, base, z0);
  ASSERT_TRUE(sat.ok);
  EXPECT_DOUBLE_EQ(sat.zMin, base + 2);
  EXPECT_DOUBLE_EQ(sat.zMax, base + 2 + (z0 - base - 2) / 3.0);
  EXPECT_DOUBLE_EQ(sat.depthMax, z0 - sat.zMin);
  // Every slab in range is deep (depth > 35) and saturated at 10 +- 0.5.
  EXPECT_NEAR(sat.value, 10, 0.5 / sat.slabs + 1e-12);
  EXPECT_NEAR(sat.median, 10, 0.5 + 1e-12);
  EXPECT_GT(sat.slabs, 10);
  int expectedSlabs = 0;
  for (double z : p.z) expectedSlabs += (z >= sat.zMin && z <= sat.zMax);
  EXPECT_EQ(sat.slabs, expectedSlabs);
}

// ---- base load ---------------------------------------------------------------------------

TEST(ApparentMass, FullWeightOnTheBaseWithoutWallFriction) {
  Scene s;
  const int layers = 6;
  int columns = buildLattice(s, layers, true);
  ApparentMass am = apparentMass(s.view(), kG);
  EXPECT_NEAR(am.mobileMass, columns * (layers - 1) * kM, 1e-12);
  EXPECT_NEAR(am.baseLoad, am.mobileMass * kG, 1e-9);
  EXPECT_NEAR(am.value, 1, 1e-12);
}

TEST(ApparentMass, CountsOnlyForcesFromMobileOnBaseAndFloor) {
  Scene s;
  int base0 = s.add({0, 0, 0.5}, true);
  int base1 = s.add({1, 0, 0.5}, true);
  int onBase = s.add({0, 0, 1.5});
  int onFloor = s.add({3, 0, 0.5});
  int loose = s.add({0, 0, 2.5});
  s.pair(onBase, base0, {0.1, 0, 2.0});              // base feels 2.0 down
  s.pair(base1, onBase, {0, 0, -0.75}, 0, 0.75);     // listed from the base side: 0.75 down
  s.wall(ContactKind::Floor, onFloor, {0, 0, kA}, {0, 0, 1.25}, 1.25);  // floor feels 1.25
  s.wall(ContactKind::Floor, base0, {0, 0, kA}, {0, 0, 9}, 9);          // the base's own: no
  s.pair(base1, base0, {1, 0, 0});                                      // base-base: no
  s.pair(loose, onBase, {0, 0, 1});                                     // mobile-mobile: no
  s.wall(ContactKind::SideWall, onFloor, {-kA, 0, 0}, {-1, 0, 0.3}, 1, 0.3);  // wall: no
  const double expected = 2.0 + 0.75 + 1.25;
  EXPECT_NEAR(baseLoad(s.view()), expected, 1e-14);
  EXPECT_NEAR(mobileMass(s.view()), 3 * kM, 1e-14);
  EXPECT_NEAR(apparentMass(s.view(), 2.0).value, expected / (3 * kM * 2.0), 1e-14);
  EXPECT_NEAR(apparentMassFromLoad(expected, 3 * kM, 2.0), expected / (6 * kM), 1e-14);
}

// ---- zeta --------------------------------------------------------------------------------

TEST(Zeta, UsesTheFrictionOfEachContactKind) {
  ContactRecord pair{ContactKind::Pair, 0, 1, {0, 0, 1}, {}, 2.0, 0.3, 0};
  ContactRecord wall{ContactKind::SideWall, 0, -1, {-0.5, 0, 0}, {}, 2.0, 0.3, 0};
  EXPECT_DOUBLE_EQ(contactZeta(pair, 0.5, 0.25), 0.3 / (0.5 * 2.0));
  EXPECT_DOUBLE_EQ(contactZeta(wall, 0.5, 0.25), 0.3 / (0.25 * 2.0));
  pair.fn = 0;
  EXPECT_TRUE(std::isnan(contactZeta(pair, 0.5, 0.25)));
}

TEST(Zeta, CoulombBinCatchesTheLimitAndRoundOff) {
  const int bins = 20;
  const double tol = 1e-9;
  EXPECT_EQ(zetaBin(0.0, bins, tol), 0);
  EXPECT_EQ(zetaBin(0.999, bins, tol), bins - 1);
  EXPECT_EQ(zetaBin(1.0, bins, tol), bins);
  EXPECT_EQ(zetaBin(1.0 - 1e-12, bins, tol), bins);
  EXPECT_EQ(zetaBin(1.0 + 1e-12, bins, tol), bins);
  EXPECT_EQ(zetaBin(1.7, bins, tol), bins);
}

TEST(Zeta, HistogramsSortContactsIntoTheirRegions) {
  Scene s;
  s.R = 5;
  s.mu = 0.5;
  s.muWall = 0.4;
  const double base = s.floorZ, z0 = 40;
  // Pair contacts between grains whose midpoint is at (r, z); zeta chosen per contact.
  auto pairAt = [&](double r, double z, double zeta) {
    int j = s.add({r, 0, z - kA});
    int i = s.add({r, 0, z + kA});
    const double fn = 2;
    s.pair(i, j, {0, 0, fn}, zeta * s.mu * fn, fn);
  };
  auto wallAt = [&](double z, double zeta) {
    int i = s.add({s.R - kA, 0, z});
    const double fn = 3;
    s.wall(ContactKind::SideWall, i, {-kA, 0, 0}, {-fn, 0, zeta * s.muWall * fn}, fn,
           zeta * s.muWall * fn);
  };
  const std::vector<double> bulkZeta = {0.225, 0.225, 0.525, 1.0};
  for (double zeta : bulkZeta) pairAt(1.0, 20, zeta);
  pairAt(4.0, 20, 0.125);  // r >= R - 2: not bulk
  pairAt(0.0, 37, 0.125);  // z >= z0 - 5: not bulk
  pairAt(0.0, 1.0, 0.125); // z < base + 2: not bulk
  const std::vector<double> wallZeta = {0.925, 1.0};
  for (double zeta : wallZeta) wallAt(20, zeta);
  wallAt(37, 0.325);  // wall top
  wallAt(5, 0.625);   // below mid-height: neither wall set
  // A floor contact is in no set; a contact without normal force has no zeta.
  int onFloor = s.add({0, 0, kA});
  s.wall(ContactKind::Floor, onFloor, {0, 0, kA}, {0, 0, 1}, 1, 0.1);
  int upper = s.add({2, 2, 20.5});
  int lower = s.add({2, 2, 19.5});
  s.pair(upper, lower, {0, 0, 0}, 0, 0);

  ZetaOptions o;
  ZetaHistograms zh = zetaHistograms(s.view(), base, z0, o);
  ASSERT_EQ(zh.binEdges.size(), static_cast<size_t>(o.bins + 2));
  EXPECT_DOUBLE_EQ(zh.binEdges[o.bins], 1.0);
  auto expectedCounts = [&](const std::vector<double>& zetas) {
    std::vector<int64_t> c(o.bins + 1, 0);
    for (double z : zetas) ++c[z >= 1 ? o.bins : static_cast<int>(std::floor(z * o.bins))];
    return c;
  };
  EXPECT_EQ(zh.bulk, expectedCounts(bulkZeta));
  EXPECT_EQ(zh.wall, expectedCounts(wallZeta));
  EXPECT_EQ(zh.wallTop, expectedCounts({0.325}));
  EXPECT_DOUBLE_EQ(zh.coulombBulk, 1.0 / 4);
  EXPECT_DOUBLE_EQ(zh.coulombWall, 1.0 / 2);
  EXPECT_DOUBLE_EQ(zh.coulombWallTop, 0.0);
  EXPECT_EQ(zh.undefined, 1);
  EXPECT_DOUBLE_EQ(zh.regions.bulk.rMax, s.R - o.bulkWallInset);
  EXPECT_DOUBLE_EQ(zh.regions.bulk.zMin, base + o.bulkAboveBase);
  EXPECT_DOUBLE_EQ(zh.regions.bulk.zMax, z0 - o.bulkBelowTop);
  EXPECT_DOUBLE_EQ(zh.regions.wallZMin, base + 0.25 * (z0 - base));
  EXPECT_DOUBLE_EQ(zh.regions.wallZMax, base + 0.75 * (z0 - base));
  EXPECT_DOUBLE_EQ(zh.regions.wallTopZMin, z0 - o.wallTopDepth);
}

TEST(Options, BadValuesThrowNamingTheField) {
  Scene s;
  s.add({0, 0, 1});
  ZetaOptions zo;
  zo.bins = 0;
  try {
    zetaHistograms(s.view(), 0, 10, zo);
    FAIL() << "bins = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ZetaOptions.bins"), std::string::npos) << e.what();
  }
  HeightOptions ho;
  ho.topFraction = 1.5;
  EXPECT_THROW(pileHeight(s.view(), ho), std::invalid_argument);
  DisplacementOptions dopt;
  dopt.mapRBin = 0;
  EXPECT_THROW(displacements(s.view(), s.view(), 50, dopt), std::invalid_argument);
  SaturationOptions so;
  so.fraction = 0;
  EXPECT_THROW(saturationStress(StressProfile{}, 0, 10, so), std::invalid_argument);
}

TEST(Zeta, EmptySetHasNoCoulombFraction) {
  Scene s;
  s.add({0, 0, 1});
  ZetaHistograms zh = zetaHistograms(s.view(), 0, 10);
  EXPECT_TRUE(std::isnan(zh.coulombBulk));
  EXPECT_EQ(zh.bulk, std::vector<int64_t>(ZetaOptions{}.bins + 1, 0));
}

// ---- displacements -----------------------------------------------------------------------

TEST(Displacements, HistogramAndMapOfChosenMoves) {
  Scene from;
  from.R = 5;
  const double z0 = 50;  // selection: 10 <= z < 40
  struct Move { Vec3 p; double dz; };
  const std::vector<Move> selected = {
      {{0.5, 0, 15.0}, -0.25}, {{0, 0.5, 15.5}, -0.45}, {{4.5, 0, 15.0}, 2.95}};
  for (const Move& m : selected) from.add(m.p);
  from.add({0, 0, 5});         // below the selection
  from.add({0, 0, 45});        // in the top edge region
  from.add({1, 1, 20}, true);  // immobile
  int lost = from.add({2, 0, 20});  // selected but missing from the final state

  // Final state: same grains in reverse order (matching must go by id), one lost.
  Scene to = from;
  for (size_t k = 0; k < selected.size(); ++k) to.pos[k].z += selected[k].dz;
  to.pos.erase(to.pos.begin() + lost);
  to.vel.erase(to.vel.begin() + lost);
  to.radius.erase(to.radius.begin() + lost);
  to.mass.erase(to.mass.begin() + lost);
  to.immobile.erase(to.immobile.begin() + lost);
  to.id.erase(to.id.begin() + lost);
  std::reverse(to.pos.begin(), to.pos.end());
  std::reverse(to.vel.begin(), to.vel.end());
  std::reverse(to.radius.begin(), to.radius.end());
  std::reverse(to.mass.begin(), to.mass.end());
  std::reverse(to.immobile.begin(), to.immobile.end());
  std::reverse(to.id.begin(), to.id.end());

  DisplacementOptions o;
  Displacements d = displacements(from.view(), to.view(), z0, o);
  EXPECT_DOUBLE_EQ(d.zMin, from.floorZ + o.minHeightAboveFloor);
  EXPECT_DOUBLE_EQ(d.zMax, z0 - o.topExclusion);
  EXPECT_EQ(d.selected, static_cast<int64_t>(selected.size()));
  EXPECT_EQ(d.unmatched, 1);

  // Histogram of dz/d (d = 1): every move in the bin whose edges enclose it.
  ASSERT_EQ(d.histogramEdges.size(), d.histogramCounts.size() + 1);
  int64_t total = 0;
  for (int64_t c : d.histogramCounts) total += c;
  EXPECT_EQ(total, static_cast<int64_t>(selected.size()));
  for (const Move& m : selected) {
    double x = m.dz / (2 * kA);
    auto it = std::upper_bound(d.histogramEdges.begin(), d.histogramEdges.end(), x);
    ASSERT_NE(it, d.histogramEdges.begin());
    ASSERT_NE(it, d.histogramEdges.end());
    size_t bin = (it - d.histogramEdges.begin()) - 1;
    EXPECT_GE(d.histogramCounts[bin], 1) << "dz/d = " << x;
    EXPECT_NEAR(d.histogramEdges[bin + 1] - d.histogramEdges[bin], o.histogramBinWidth, 1e-12);
  }

  // Map: mean dz per (r, z) bin of the initial position, NaN where empty.
  ASSERT_EQ(d.rEdges.size(), static_cast<size_t>(std::ceil(from.R / o.mapRBin)) + 1);
  ASSERT_EQ(d.meanDz.size() + 1, d.zEdges.size());
  auto cell = [&](Vec3 p) {
    size_t ir = static_cast<size_t>(std::hypot(p.x, p.y) / o.mapRBin);
    size_t iz = static_cast<size_t>((p.z - d.zMin) / o.mapZBin);
    return std::make_pair(iz, ir);
  };
  std::vector<std::vector<double>> sum(d.meanDz.size(), std::vector<double>(d.rEdges.size() - 1));
  std::vector<std::vector<int>> count(sum.size(), std::vector<int>(d.rEdges.size() - 1));
  for (const Move& m : selected) {
    auto [iz, ir] = cell(m.p);
    sum[iz][ir] += m.dz;
    ++count[iz][ir];
  }
  for (size_t iz = 0; iz < sum.size(); ++iz)
    for (size_t ir = 0; ir < sum[iz].size(); ++ir) {
      EXPECT_EQ(d.mapCounts[iz][ir], count[iz][ir]);
      if (count[iz][ir] == 0)
        EXPECT_TRUE(std::isnan(d.meanDz[iz][ir]));
      else
        EXPECT_NEAR(d.meanDz[iz][ir], sum[iz][ir] / count[iz][ir], 1e-12);
    }
}

TEST(Displacements, NothingSelectedGivesEmptyHistogram) {
  Scene s;
  s.add({0, 0, 3});
  Displacements d = displacements(s.view(), s.view(), 50);
  EXPECT_EQ(d.selected, 0);
  EXPECT_TRUE(d.histogramCounts.empty());
  for (const auto& row : d.meanDz)
    for (double v : row) EXPECT_TRUE(std::isnan(v));
}

// ---- the stress of each grain ------------------------------------------------------------

TEST(GrainStress, ColumnGrainCarriesTheWeightAboveItOverItsVolume) {
  // The stacked column: grain k is pressed by (n - 1 - k) m g from above and (n - k) m g from
  // below; half of each pair's b F (b = 1 d) is its own, the floor contact (b = a) all of it.
  Scene s;
  const int n = 6;
  stackColumn(s, n);
  const std::vector<GrainStress> g = grainStresses(s.view());
  ASSERT_EQ(g.size(), static_cast<size_t>(n));
  const double volume = 4.0 / 3.0 * kPi * kA * kA * kA;
  for (int k = 0; k < n; ++k) {
    const double above = 0.5 * (n - 1 - k) * kM * kG;
    const double below = k == 0 ? kA * n * kM * kG : 0.5 * (n - k) * kM * kG;
    EXPECT_NEAR(g[k].zz, (above + below) / volume, 1e-12) << k;
    EXPECT_GT(g[k].zz, 0) << "compressive must be positive";
    for (double c : {g[k].xx, g[k].yy, g[k].xy, g[k].xz, g[k].yz}) EXPECT_NEAR(c, 0, 1e-15);
  }
}

TEST(GrainStress, SummedOverASlabItIsTheSlabProfile) {
  // One definition: V_i sigma_i summed over the grains of a slab, over the slab's volume, is
  // the slab profile, kinetic part included, for any slab thickness.
  Scene s;
  buildLattice(s, 8, true);
  for (size_t i = 0; i < s.vel.size(); i += 7) s.vel[i] = {0.01, -0.02, 0.03 * (i % 3)};
  const std::vector<GrainStress> g = grainStresses(s.view());
  const double volume = 4.0 / 3.0 * kPi * kA * kA * kA;
  for (double h : {1.0, 2.0, 0.5}) {
    const StressProfile p = stressProfile(s.view(), s.floorZ, s.floorZ + 8, {h});
    std::vector<double> sum(p.z.size(), 0.0);
    for (size_t i = 0; i < s.pos.size(); ++i) {
      const double k = std::floor((s.pos[i].z - (p.z[0] - h / 2)) / h);
      if (k >= 0 && k < static_cast<double>(sum.size())) sum[static_cast<size_t>(k)] += volume * g[i].zz;
    }
    for (size_t k = 0; k < sum.size(); ++k)
      EXPECT_NEAR(sum[k] / slabVolume(s.R, h), p.sigmaZZ[k], 1e-12 * (1 + std::fabs(p.sigmaZZ[k]))) << h << " " << k;
  }
}

TEST(GrainStress, ShearContactIsSymmetric) {
  // A tilted pair force gives an off-diagonal part; the tensor is symmetrised.
  Scene s;
  int i = s.add({0, 0, 1.5}), j = s.add({0, 0, 0.5});
  s.pair(i, j, {0.3, 0, 2.0});
  const std::vector<GrainStress> g = grainStresses(s.view());
  const double volume = 4.0 / 3.0 * kPi * kA * kA * kA;
  EXPECT_NEAR(g[0].xz, 0.5 * 0.5 * (1.0 * 0.3) / volume, 1e-14);  // b = (0, 0, 1)
  EXPECT_NEAR(g[1].xz, g[0].xz, 1e-14);
  EXPECT_NEAR(g[0].zz, 0.5 * 2.0 / volume, 1e-14);
}

// ---- coarse-grained fields ---------------------------------------------------------------

namespace {

// The field integrated over the cross-section at row l, over pi R^2 (the ring areas 2 pi r dr).
double crossSectionMean(const CoarseGrainedResult::Field& f, const CoarseGrainedResult& c, size_t l, double R) {
  const double dr = c.r[1] - c.r[0];
  double sum = 0;
  for (size_t k = 0; k < c.r.size(); ++k) sum += f[l][k] * 2 * kPi * c.r[k] * dr;
  return sum / (kPi * R * R);
}

}  // namespace

TEST(CoarseGrain, TotalMassIsTheGrainsMass) {
  Scene s;
  buildLattice(s, 6, true);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (Vec3& p : s.pos) p = p + Vec3{jitter(rng), jitter(rng), jitter(rng)};
  for (double w : {0.5, 1.0}) {
    const CoarseGrainedResult c = coarseGrain(s.view(), {w, w / 2});
    const double h = c.r[1] - c.r[0];
    double mass = 0;
    for (size_t l = 0; l < c.z.size(); ++l)
      for (size_t k = 0; k < c.r.size(); ++k) mass += c.density[l][k] * 2 * kPi * c.r[k] * h * h;
    EXPECT_NEAR(mass / (kM * s.pos.size()), 1.0, 1e-3) << "w " << w;
  }
}

TEST(CoarseGrain, CrossSectionMeanOfSigmaZZIsTheSlabProfile) {
  // w = 0.5 d within slabs of 1 d: the field averaged over the nodes of a slab and over the
  // cross-section is the slab profile (the same virial, smoothed).
  Scene s;
  const int layers = 12;
  buildLattice(s, layers, true);
  const CoarseGrainedResult c = coarseGrain(s.view(), {0.5, 0.25});
  const StressProfile p = stressProfile(s.view(), s.floorZ, s.floorZ + layers, {1.0});
  for (size_t slab = 3; slab + 3 < static_cast<size_t>(layers); ++slab) {
    double mean = 0;
    int nodes = 0;
    for (size_t l = 0; l < c.z.size(); ++l)
      if (c.z[l] > s.floorZ + slab && c.z[l] < s.floorZ + slab + 1) {
        mean += crossSectionMean(c.sigmaZZ, c, l, s.R);
        ++nodes;
      }
    ASSERT_EQ(nodes, 4);
    EXPECT_NEAR(mean / nodes, p.sigmaZZ[slab], 2e-3 * p.sigmaZZ[slab]) << "slab " << slab;
  }
}

TEST(CoarseGrain, LatticeUnderItsWeightHasTheAnalyticStressAndDensity) {
  // A simple cubic lattice (spacing d, mass m) carrying its weight on vertical contacts: inside
  // it, sigma_zz at the centre of layer k is (grains above the centre) m g / d^2, sigma_rr and
  // sigma_rz vanish, and the density is m / d^3. w = 1 d smooths the lattice's period out.
  Scene s;
  s.R = 8;
  const int layers = 16;
  buildLattice(s, layers, true);
  const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.5});
  for (int layer = 5; layer <= 10; ++layer) {
    const double centre = s.floorZ + kA + layer;
    // The two rows either side of the centre, at +-0.25 d: their mean is the value at the centre.
    std::vector<size_t> rows;
    for (size_t l = 0; l < c.z.size(); ++l)
      if (std::fabs(std::fabs(c.z[l] - centre) - 0.25) < 1e-9) rows.push_back(l);
    ASSERT_EQ(rows.size(), 2u) << layer;
    for (size_t k = 0; c.r[k] < 3.0; ++k) {
      auto at = [&](const CoarseGrainedResult::Field& f) { return 0.5 * (f[rows[0]][k] + f[rows[1]][k]); };
      const double expected = (layers - layer - 0.5) * kM * kG;
      EXPECT_NEAR(at(c.sigmaZZ), expected, 2e-3 * expected) << "layer " << layer << " r " << c.r[k];
      EXPECT_NEAR(at(c.sigmaRR), 0.0, 1e-6);
      EXPECT_NEAR(at(c.sigmaRZ), 0.0, 1e-6);
      EXPECT_NEAR(at(c.density), kM, 2e-3);
    }
  }
}

TEST(CoarseGrain, ZetaIsTheMeanMobilisationWhereThereAreContacts) {
  Scene s;
  buildLattice(s, 6, true);
  for (ContactRecord& c : s.contacts) c.ft = 0.25 * c.fn;  // zeta = 0.5 everywhere (mu = mu_w = 0.5)
  const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.5});
  size_t known = 0;
  for (size_t l = 0; l < c.z.size(); ++l)
    for (size_t k = 0; k < c.r.size(); ++k)
      if (std::isfinite(c.zeta[l][k])) {
        ++known;
        EXPECT_NEAR(c.zeta[l][k], 0.5, 1e-5);
      }
  EXPECT_GT(known, c.r.size() * 4);
  EXPECT_TRUE(std::isnan(c.zeta.back().back()));  // far above and outside the pile
  EXPECT_THROW(coarseGrain(s.view(), {0.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(coarseGrain(s.view(), {1.0, -1.0}), std::invalid_argument);
}

TEST(CoarseGrain, ZetaOfTwoPopulationsIsWeightedByTheKernelAlone) {
  // Two populations: the contacts below the plane z = 6 d mobilised to zeta 0.2, those above
  // to 0.8, those in it to 0.5. Every layer of contacts is the same set of points, so at a node
  // in the plane the kernel weights of the layers k d below and k d above are equal, and the
  // field is 0.5 there however far the kernel reaches. The lower contacts carry more force (the
  // weight above them): a field weighted by fn, or by the virial, would lean towards 0.2 there.
  // Far from the plane each population gives its own value.
  Scene s;
  const int layers = 12;
  buildLattice(s, layers, true);
  const double plane = s.floorZ + 6;
  for (ContactRecord& ct : s.contacts) {
    const double z = s.pos[ct.i].z - 0.5 * ct.branch.z;  // the contact point of two equal spheres
    const double zeta = z < plane - 1e-9 ? 0.2 : z > plane + 1e-9 ? 0.8 : 0.5;
    ct.ft = zeta * s.mu * ct.fn;
  }
  // Rows at floor + (l + 1/2) 0.8 d - 4 d (the grid's anchor): one row lies in the plane.
  const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.8});
  size_t inPlane = 0, low = 0, high = 0;
  for (size_t l = 0; l < c.z.size(); ++l)
    for (size_t k = 0; k < c.r.size(); ++k) {
      const double zeta = c.zeta[l][k];
      if (!std::isfinite(zeta)) continue;
      if (std::fabs(c.z[l] - plane) < 1e-9) {
        ++inPlane;
        EXPECT_NEAR(zeta, 0.5, 1e-5) << "r " << c.r[k];
      } else if (c.z[l] < s.floorZ + 1.5) {  // every contact within 4 w below the plane's reach
        ++low;
        EXPECT_NEAR(zeta, 0.2, 1e-5) << "z " << c.z[l] << " r " << c.r[k];
      } else if (c.z[l] > plane + 4.5 && c.z[l] < s.floorZ + layers) {
        ++high;
        EXPECT_NEAR(zeta, 0.8, 1e-5) << "z " << c.z[l] << " r " << c.r[k];
      }
    }
  EXPECT_GT(inPlane, 5u);
  EXPECT_GT(low, 5u);
  EXPECT_GT(high, 5u);
}

namespace {

// The field summed over the whole grid, each node with its ring's volume 2 pi r h^2: a
// contact's share is its virial b F (the branch integral of a normalised kernel), a grain's
// kinetic share m v v, less the weight beyond the cut-off (at most 1.1e-3).
double gridTotal(const CoarseGrainedResult::Field& f, const CoarseGrainedResult& c) {
  const double h = c.r[1] - c.r[0];
  double sum = 0;
  for (size_t l = 0; l < c.z.size(); ++l)
    for (size_t k = 0; k < c.r.size(); ++k) sum += f[l][k] * 2 * kPi * c.r[k] * h * h;
  return sum;
}

}  // namespace

TEST(CoarseGrain, EachPartLandsInItsCylindricalComponent) {
  const double f = 3.0;
  {
    // A radial pair on the x axis, 3 and 4 d out: all of its virial is sigma_rr.
    Scene s;
    s.R = 6;
    const int i = s.add({4, 0, 5}), j = s.add({3, 0, 5});
    s.pair(i, j, {f, 0, 0});
    const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.25});
    EXPECT_NEAR(gridTotal(c.sigmaRR, c), f, 2e-3 * f);
    EXPECT_NEAR(gridTotal(c.sigmaThetaTheta, c), 0.0, 1e-9);
    EXPECT_NEAR(gridTotal(c.sigmaZZ, c), 0.0, 1e-9);
  }
  {
    // An azimuthal pair across the x axis at x = 3: mostly sigma_thetatheta; the branch's ends
    // lie 9.5 degrees off the azimuth, so a little is radial.
    Scene s;
    s.R = 6;
    const int i = s.add({3, 0.5, 5}), j = s.add({3, -0.5, 5});
    s.pair(i, j, {0, f, 0});
    const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.25});
    const double tt = gridTotal(c.sigmaThetaTheta, c), rr = gridTotal(c.sigmaRR, c);
    EXPECT_NEAR(tt + rr, f, 2e-3 * f);  // the horizontal trace is frame-free
    EXPECT_GT(tt, 0.98 * f);
    EXPECT_LT(rr, 0.02 * f);
  }
  {
    // A pair tilted 45 degrees in the r-z plane: half its virial in each of rr, zz and rz.
    Scene s;
    s.R = 6;
    const int i = s.add({3 + std::sqrt(0.5), 0, 5 + std::sqrt(0.5)}), j = s.add({3, 0, 5});
    s.pair(i, j, {f * std::sqrt(0.5), 0, f * std::sqrt(0.5)});
    const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.25});
    for (const auto* field : {&c.sigmaRR, &c.sigmaZZ, &c.sigmaRZ}) EXPECT_NEAR(gridTotal(*field, c), f / 2, 2e-3 * f);
  }
  {
    // One grain falling at v: its kinetic part m v^2 is sigma_zz alone.
    Scene s;
    s.R = 6;
    s.add({2, 1, 5}, false, {0, 0, -0.4});
    const CoarseGrainedResult c = coarseGrain(s.view(), {1.0, 0.25});
    EXPECT_NEAR(gridTotal(c.sigmaZZ, c), kM * 0.16, 2e-3 * 0.16);
    EXPECT_NEAR(gridTotal(c.sigmaRR, c), 0.0, 1e-12);
    EXPECT_NEAR(gridTotal(c.density, c), kM, 2e-3);
  }
}
