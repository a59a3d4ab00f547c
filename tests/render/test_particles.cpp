// Particle renders (the paper's Fig. 1): cut packing, category colours, strips.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <limits>

#include "silodem/render/image_check.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/particle_figure.h"
#include "test_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

namespace {

ParticleSnapshot snapshotOf(const SyntheticPacking& p, const std::string& label,
                            const std::vector<std::pair<double, double>>& bands, double lift = 0.0,
                            double cylinder = 6.0) {
  ParticleSnapshot s;
  s.label = label;
  s.x = p.x;
  s.y = p.y;
  s.z = p.z;
  s.radius = p.radius;
  // Particles near the wall dragged up by `lift`, as when the wall moves upward.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.immobile[i] && std::hypot(p.x[i], p.y[i]) > cylinder - 1.5) s.z[i] += lift;
  s.category = categorize(p.zInitial, p.immobile, bands);
  return s;
}

OffscreenContext& context() {
  static OffscreenContext ctx;
  return ctx;
}

}  // namespace

TEST(Particles, CategorizeFollowsImmobileThenBands) {
  const auto c = categorize({0.5, 3.0, 7.0, 12.0, std::numeric_limits<double>::quiet_NaN()},
                            {1, 0, 0, 0, 0}, {{2.0, 5.0}, {10.0, 15.0}});
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0], particle_category::kBase);
  EXPECT_EQ(c[1], particle_category::kFirstBand);
  EXPECT_EQ(c[2], particle_category::kRest);
  EXPECT_EQ(c[3], particle_category::kFirstBand + 1);
  EXPECT_EQ(c[4], particle_category::kRest);
}

TEST(Particles, CutPackingShowsCategoriesInProportion) {
  TempDir dir("particles");
  const SyntheticPacking p = makePacking(6.0, 30.0);
  const ParticleSnapshot s = snapshotOf(p, "start", {{10.0, 16.0}});
  ParticleFigureOptions opt;
  opt.title = "Packing, cut through the axis";
  opt.cylinderRadius = 6.0;
  opt.bandNames = {"band: 10 <= z0 < 16 d"};
  const fs::path png = dir.path() / "particles.png";
  const ParticleFigureInfo info = renderParticles(s, opt, png, &context());
  ASSERT_GT(info.drawn, 0u);
  EXPECT_LT(info.drawn, p.size());  // the near half is cut away
  EXPECT_EQ(info.height, 1600);

  const ImageStats st = inspectPng(png, {opt.base, particle_colours::kBands[0], opt.rest}, 40.0,
                                   ColourMatch::Shaded);
  EXPECT_EQ(st.width, info.width);
  EXPECT_EQ(st.height, info.height);
  EXPECT_FALSE(st.uniform);
  const double inked = st.fractions[0] + st.fractions[1] + st.fractions[2];
  EXPECT_GT(inked, 0.05);
  // Each category's share of the coloured pixels follows its share of the drawn particles.
  const double drawn = double(info.drawn);
  const double expected[3] = {info.perCategory[particle_category::kBase] / drawn,
                              info.perCategory[particle_category::kFirstBand] / drawn,
                              info.perCategory[particle_category::kRest] / drawn};
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(expected[k], 0.0);
    EXPECT_NEAR(st.fractions[k] / inked, expected[k], 0.35 * expected[k] + 0.01) << "category " << k;
  }
}

TEST(Particles, StripOfSnapshotsWithSeveralBands) {
  TempDir dir("strip");
  const SyntheticPacking p = makePacking(6.0, 30.0);
  const std::vector<std::pair<double, double>> bands{{6.0, 10.0}, {18.0, 22.0}};
  std::vector<ParticleSnapshot> snaps{snapshotOf(p, "start", bands),
                                      snapshotOf(p, "moving-1\nwall +2 d", bands, 1.0),
                                      snapshotOf(p, "stop\nwall +4 d", bands, 2.5),
                                      snapshotOf(p, "relaxed", bands, 2.4)};
  ParticleFigureOptions opt;
  opt.title = "Upward wall movement";
  opt.cylinderRadius = 6.0;
  opt.bandNames = {"6 <= z0 < 10 d", "18 <= z0 < 22 d"};
  const fs::path png = dir.path() / "strip.png";
  const ParticleFigureInfo info = renderParticleStrip(snaps, opt, png, &context());
  EXPECT_EQ(info.width, 1600);
  const ImageStats st = inspectPng(png, {particle_colours::kBands[0], particle_colours::kBands[1]},
                                   40.0, ColourMatch::Shaded);
  EXPECT_EQ(st.width, 1600);
  EXPECT_FALSE(st.uniform);
  EXPECT_GT(st.fractions[0], 0.005);
  EXPECT_GT(st.fractions[1], 0.005);
}

TEST(Particles, EmptyAndOddSnapshotsStillDraw) {
  TempDir dir("oddparticles");
  ParticleSnapshot empty{"empty", {}, {}, {}, {}, {}};
  ParticleSnapshot odd{"odd", {0.0, std::numeric_limits<double>::quiet_NaN(), 1.0},
                       {-1.0, 0.0, -2.0}, {3.0, 4.0, 5.0}, {0.5, 0.5, -1.0}, {7, 1}};
  ParticleFigureOptions opt;
  opt.title = "odd";
  EXPECT_NO_THROW(renderParticleStrip({empty, odd}, opt, dir.path() / "odd.png", &context()));
  EXPECT_NO_THROW(renderParticleStrip({}, opt, dir.path() / "none.png", &context()));
  EXPECT_TRUE(fs::exists(dir.path() / "odd.png"));
}
