// Janssen and Vanel-Clement fits: recover known parameters from noisy synthetic profiles,
// report uncertainties that match the actual scatter of the estimates, keep the excluded
// depth range out, and refuse data that cannot be fitted.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "silodem/studies/fits.h"

using namespace silodem::studies;

namespace {

constexpr double kPi = 3.14159265358979323846;
// A random close packing: phi = 0.6, rho = phi m / (pi d^3 / 6).
const double kRho = 0.6 * 6 / kPi;
constexpr double kG = 1;
constexpr double kMuWall = 0.5;
constexpr double kR = 10;

struct Profile {
  std::vector<double> z, sigma;
};

// sigma at slab centres z = z0 - depth, depth = 0.5, 1.5, ... < maxDepth, plus Gaussian noise.
Profile sample(const std::function<double(double)>& model, double z0, double maxDepth,
               double noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  Profile p;
  for (double depth = 0.5; depth < maxDepth; depth += 1) {
    p.z.push_back(z0 - depth);
    p.sigma.push_back(model(depth) + noise * gauss(rng));
  }
  return p;
}

ProfileFitSetup setupFor(double z0) {
  ProfileFitSetup s;
  s.z0 = z0;
  s.rho = kRho;
  s.g = kG;
  s.muWall = kMuWall;
  s.cylinderRadius = kR;
  return s;
}

auto janssen(double l) {
  return [l](double depth) { return janssenStress(depth, kRho, kG, l); };
}
auto vanelClement(double a, double l) {
  return [a, l](double depth) { return vanelClementStress(depth, kRho, kG, a, l); };
}

// Noise of 0.2 mg/d^2 is about 1.5 % of the saturation stress rho g l for l = 12: the scatter
// of a slab profile of a settled pile of this size.
constexpr double kNoise = 0.2;

}  // namespace

TEST(Models, VanelClementIsHydrostaticAboveAAndJanssenBelow) {
  const double a = 7, l = 11;
  EXPECT_DOUBLE_EQ(vanelClementStress(3, kRho, kG, a, l), kRho * kG * 3);
  EXPECT_NEAR(vanelClementStress(a + 20, kRho, kG, a, l),
              kRho * kG * a + janssenStress(20, kRho, kG, l), 1e-12);
  EXPECT_EQ(janssenStress(-1, kRho, kG, l), 0);
  // With a = 0 the form is Janssen's.
  EXPECT_NEAR(vanelClementStress(15, kRho, kG, 0, l), janssenStress(15, kRho, kG, l), 1e-12);
}

TEST(Janssen, ExactDataGivesExactLength) {
  const double l = 12, z0 = 100;
  Profile p = sample(janssen(l), z0, 90, 0, 1);
  ProfileFit f = fitJanssen(p.z, p.sigma, setupFor(z0));
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.l, l, 1e-6 * l);
  EXPECT_NEAR(f.kappa, kR / (2 * kMuWall * l), 1e-6);
  EXPECT_LT(f.rmsResidual, 1e-8);
  EXPECT_EQ(f.model, "janssen");
}

TEST(Janssen, RecoversLengthFromNoisyProfile) {
  const double l = 12, z0 = 100;
  Profile p = sample(janssen(l), z0, 90, kNoise, 20240611);
  ProfileFit f = fitJanssen(p.z, p.sigma, setupFor(z0));
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_NEAR(f.l, l, 0.03 * l);
  EXPECT_LT(std::abs(f.l - l), 3 * f.lErr);
  const double kappa = kR / (2 * kMuWall * l);
  EXPECT_LT(std::abs(f.kappa - kappa), 3 * f.kappaErr);
  // The residual estimates the noise it was given.
  EXPECT_NEAR(f.rmsResidual, kNoise, 0.25 * kNoise);
  EXPECT_EQ(f.n, static_cast<int>(p.z.size()));
}

TEST(Janssen, UncertaintyCoversTheTruthAsOftenAsOneSigmaShould) {
  // For Gaussian errors |l - l_true| < l_err in 68.3 % of repeats; with 200 repeats the
  // binomial spread is 3.3 %, so [58 %, 78 %] is a 3-sigma band.
  const double l = 20, z0 = 120;
  int inside = 0, total = 200;
  double pullSum = 0;
  for (int k = 0; k < total; ++k) {
    Profile p = sample(janssen(l), z0, 110, kNoise, 1000 + k);
    ProfileFit f = fitJanssen(p.z, p.sigma, setupFor(z0));
    ASSERT_TRUE(f.ok) << f.reason;
    if (std::abs(f.l - l) < f.lErr) ++inside;
    pullSum += (f.l - l) / f.lErr;
  }
  double fraction = double(inside) / total;
  EXPECT_GT(fraction, 0.58);
  EXPECT_LT(fraction, 0.78);
  // Mean pull: 0 within 3 / sqrt(200).
  EXPECT_LT(std::abs(pullSum / total), 3 / std::sqrt(double(total)));
}

TEST(VanelClement, ExactDataFromEveryStart) {
  // A deep hydrostatic zone tests that the several starts find the global minimum.
  for (double a : {5.0, 25.0, 60.0}) {
    const double l = 15, z0 = 130;
    Profile p = sample(vanelClement(a, l), z0, 120, 0, 1);
    ProfileFit f = fitVanelClement(p.z, p.sigma, setupFor(z0));
    ASSERT_TRUE(f.ok) << "a = " << a << ": " << f.reason;
    EXPECT_NEAR(f.a, a, 1e-4) << "a = " << a;
    EXPECT_NEAR(f.l, l, 1e-4) << "a = " << a;
  }
}

TEST(VanelClement, RecoversAAndLFromNoisyProfile) {
  const double a = 20, l = 15, z0 = 130;
  Profile p = sample(vanelClement(a, l), z0, 120, kNoise, 777);
  ProfileFit f = fitVanelClement(p.z, p.sigma, setupFor(z0));
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.model, "vanel-clement");
  EXPECT_NEAR(f.a, a, 0.1 * a);
  EXPECT_NEAR(f.l, l, 0.05 * l);
  EXPECT_LT(std::abs(f.a - a), 3 * f.aErr);
  EXPECT_LT(std::abs(f.l - l), 3 * f.lErr);
  EXPECT_GT(f.aErr, 0);
  EXPECT_NEAR(f.rmsResidual, kNoise, 0.25 * kNoise);
}

TEST(VanelClement, UncertaintiesCoverTheTruthAsOftenAsOneSigmaShould) {
  // 120 repeats: binomial spread 4.2 %, 3-sigma band [55 %, 81 %].
  const double a = 20, l = 15, z0 = 130;
  int insideA = 0, insideL = 0, total = 120;
  for (int k = 0; k < total; ++k) {
    Profile p = sample(vanelClement(a, l), z0, 120, kNoise, 5000 + k);
    ProfileFit f = fitVanelClement(p.z, p.sigma, setupFor(z0));
    ASSERT_TRUE(f.ok) << f.reason;
    insideA += std::abs(f.a - a) < f.aErr;
    insideL += std::abs(f.l - l) < f.lErr;
  }
  EXPECT_GT(double(insideA) / total, 0.55);
  EXPECT_LT(double(insideA) / total, 0.81);
  EXPECT_GT(double(insideL) / total, 0.55);
  EXPECT_LT(double(insideL) / total, 0.81);
}

TEST(FitRange, PointsOutsideTheDepthRangeAreIgnored) {
  // Spoil the base region (depth > 80) and the top 2 d; the fit must not see them.
  const double l = 12, z0 = 100;
  Profile clean = sample(janssen(l), z0, 95, kNoise, 42);
  Profile spoiled = clean;
  Profile kept;
  ProfileFitSetup s = setupFor(z0);
  s.depthMin = 2;
  s.depthMax = 80;
  for (size_t k = 0; k < clean.z.size(); ++k) {
    double depth = z0 - clean.z[k];
    if (depth < s.depthMin || depth > s.depthMax) {
      spoiled.sigma[k] = 5 * clean.sigma[k] + 50;
    } else {
      kept.z.push_back(clean.z[k]);
      kept.sigma.push_back(clean.sigma[k]);
    }
  }
  ProfileFit fs = fitJanssen(spoiled.z, spoiled.sigma, s);
  ProfileFit fk = fitJanssen(kept.z, kept.sigma, setupFor(z0));
  ASSERT_TRUE(fs.ok) << fs.reason;
  ASSERT_TRUE(fk.ok) << fk.reason;
  EXPECT_NEAR(fs.l, fk.l, 1e-9 * fk.l);
  EXPECT_EQ(fs.n, static_cast<int>(kept.z.size()));
  EXPECT_GE(fs.depthMin, s.depthMin);
  EXPECT_LE(fs.depthMax, s.depthMax);
}

TEST(FitFailure, ConstantZeroProfile) {
  Profile p = sample([](double) { return 0.0; }, 100, 90, 0, 1);
  ProfileFit j = fitJanssen(p.z, p.sigma, setupFor(100));
  ProfileFit v = fitVanelClement(p.z, p.sigma, setupFor(100));
  EXPECT_FALSE(j.ok);
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(j.reason.empty());
  EXPECT_FALSE(v.reason.empty());
}

TEST(FitFailure, TwoPoints) {
  std::vector<double> z = {90, 80}, sigma = {5, 8};
  EXPECT_FALSE(fitJanssen(z, sigma, setupFor(100)).ok);
  EXPECT_FALSE(fitVanelClement(z, sigma, setupFor(100)).ok);
}

TEST(FitFailure, NaNInTheRangeButNotOutsideIt) {
  const double z0 = 100;
  Profile p = sample(janssen(12), z0, 90, kNoise, 3);
  ProfileFitSetup s = setupFor(z0);
  s.depthMax = 60;
  Profile outside = p;
  outside.sigma.back() = std::nan("");  // depth 89.5, excluded
  EXPECT_TRUE(fitJanssen(outside.z, outside.sigma, s).ok);
  Profile inside = p;
  inside.sigma[10] = std::nan("");  // depth 10.5
  ProfileFit f = fitJanssen(inside.z, inside.sigma, s);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("non-finite"), std::string::npos) << f.reason;
  EXPECT_FALSE(fitVanelClement(inside.z, inside.sigma, s).ok);
}

TEST(FitFailure, BadSetupOrShapes) {
  Profile p = sample(janssen(12), 100, 90, 0, 1);
  ProfileFitSetup s = setupFor(100);
  s.rho = std::nan("");
  EXPECT_FALSE(fitJanssen(p.z, p.sigma, s).ok);
  std::vector<double> shorter(p.sigma.begin(), p.sigma.end() - 1);
  EXPECT_FALSE(fitJanssen(p.z, shorter, setupFor(100)).ok);
  ProfileFitSetup empty = setupFor(100);
  empty.depthMin = 200;
  EXPECT_FALSE(fitJanssen(p.z, p.sigma, empty).ok);
}

TEST(FitFailure, EvaluationBudgetExhaustedIsNonConvergence) {
  const double z0 = 130;
  Profile p = sample(vanelClement(20, 15), z0, 120, kNoise, 9);
  ProfileFitSetup s = setupFor(z0);
  s.maxEvaluations = 1;
  ProfileFit j = fitJanssen(p.z, p.sigma, s);
  ProfileFit v = fitVanelClement(p.z, p.sigma, s);
  EXPECT_FALSE(j.ok);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(j.reason.find("converge"), std::string::npos) << j.reason;
  EXPECT_NE(v.reason.find("converge"), std::string::npos) << v.reason;
}

TEST(FitFailure, HydrostaticProfileHasNoDecayLength) {
  // rho g (z0 - z) all the way down: l is unbounded and a would pass the deepest point.
  const double z0 = 100;
  Profile p = sample([](double depth) { return kRho * kG * depth; }, z0, 90, 0, 1);
  ProfileFit j = fitJanssen(p.z, p.sigma, setupFor(z0));
  ProfileFit v = fitVanelClement(p.z, p.sigma, setupFor(z0));
  EXPECT_FALSE(j.ok) << "l = " << j.l;
  EXPECT_FALSE(v.ok) << "a = " << v.a << ", l = " << v.l;
  EXPECT_NE(j.reason.find("hydrostatic"), std::string::npos) << j.reason;
  EXPECT_NE(v.reason.find("hydrostatic"), std::string::npos) << v.reason;
}

// The stress under a wall moved down: the Janssen balance with the wall friction reversed.
TEST(ReversedJanssen, SatisfiesTheReversedBalance) {
  // d sigma / dD = rho g + sigma / l: checked by a central difference.
  const double l = 6, D = 20, h = 1e-4;
  const double slope = (reversedJanssenStress(D + h, kRho, kG, l) - reversedJanssenStress(D - h, kRho, kG, l)) / (2 * h);
  EXPECT_NEAR(slope, kRho * kG + reversedJanssenStress(D, kRho, kG, l) / l, 1e-5 * slope);
  EXPECT_EQ(reversedJanssenStress(-1, kRho, kG, l), 0);
  // Near the top it is hydrostatic, as Janssen's is.
  EXPECT_NEAR(reversedJanssenStress(1e-3, kRho, kG, l), kRho * kG * 1e-3, 1e-4 * kRho * kG * 1e-3);  // + D^2/(2l)
}

TEST(ReversedJanssen, RecoversTheGrowthLengthFromNoisyProfile) {
  // Relative noise of 3 %: the slabs of a jammed pile scatter in proportion to their stress.
  const double l = 6, z0 = 36;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0, 1);
  Profile p;
  for (double depth = 0.5; depth < 33; depth += 1) {
    p.z.push_back(z0 - depth);
    p.sigma.push_back(reversedJanssenStress(depth, kRho, kG, l) * (1 + 0.03 * gauss(rng)));
  }
  ProfileFitSetup s = setupFor(z0);
  s.cylinderRadius = 5;
  const ProfileFit f = fitReversedJanssen(p.z, p.sigma, s);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.model, "janssen-reversed");
  EXPECT_NEAR(f.l, l, 0.03 * l);
  EXPECT_NEAR(f.kappa, 5 / (2 * kMuWall * l), 0.03 * f.kappa);
  // A saturating (ordinary Janssen) profile is not of this form: either refused, or fitted far
  // worse than the Janssen fit of the same data.
  const Profile j = sample(janssen(12), 100, 90, kNoise, 3);
  const ProfileFit r = fitReversedJanssen(j.z, j.sigma, setupFor(100));
  const ProfileFit ok = fitJanssen(j.z, j.sigma, setupFor(100));
  ASSERT_TRUE(ok.ok);
  EXPECT_TRUE(!r.ok || r.rmsResidual > 10 * ok.rmsResidual) << r.l << " " << r.rmsResidual;
}
