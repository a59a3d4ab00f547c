// Particle renders (the paper's Fig. 1): cut packing, category colours, strips and their captions.

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkTextProperty.h>

#include <chrono>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "panel_captions.h"
#include "silodem/render/image_check.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/particle_figure.h"
#include "test_fixture.h"
#include "text_style.h"

namespace fs = std::filesystem;
using namespace silodem::render;
using silodem::render::detail::fitPanelCaptions;
using silodem::render::detail::PanelCaptions;
using silodem::render::detail::setFont;
using silodem::render::detail::textBox;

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

// Captions as the study writes them, long enough to run into each other over six panels.
TEST(Particles, CaptionsFitTheirPanelWidth) {
  const std::vector<std::string> captions{"moving-5\nt = 2.5 \u03c4, wall +0.25 d",
                                          "relaxed\nt = 12.5 \u03c4, wall +0.5 d"};
  const PanelCaptions roomy = fitPanelCaptions(captions, 1000.0, 24, 14);
  EXPECT_EQ(roomy.texts, captions);  // fits as it is: left alone
  EXPECT_EQ(roomy.font, 24);
  EXPECT_EQ(roomy.lines, 2);

  const PanelCaptions narrow = fitPanelCaptions(captions, 200.0, 24, 14);
  EXPECT_EQ(narrow.texts[0], "moving-5\nt = 2.5 \u03c4,\nwall +0.25 d");  // broken after the comma
  EXPECT_EQ(narrow.lines, 3);
  EXPECT_GE(narrow.font, 14);
  vtkNew<vtkTextProperty> property;
  setFont(property, narrow.font);
  for (const std::string& text : narrow.texts) {
    std::size_t from = 0;
    for (std::size_t to = 0; to != std::string::npos; from = to + 1) {
      to = text.find('\n', from);
      const std::string line = text.substr(from, to == std::string::npos ? std::string::npos : to - from);
      const auto box = textBox(property, line);
      EXPECT_LE(box[1] - box[0], 200) << line;
    }
  }
}

// Six panels, as a strip of a long run has: every caption is drawn apart from its neighbours,
// in a readable size, and the pixels between them are blank.
TEST(Particles, SixPanelStripCaptionsDoNotOverlap) {
  TempDir dir("strip6");
  const SyntheticPacking p = makePacking(6.0, 30.0);
  const std::vector<std::pair<double, double>> bands{{6.0, 10.0}};
  const char* names[] = {"start", "moving-2", "moving-4", "moving-5", "moving-7", "relaxed"};
  const char* whens[] = {"t = 0 \u03c4, wall 0 d",        "t = 1 \u03c4, wall +0.1 d",
                         "t = 2 \u03c4, wall +0.2 d",     "t = 2.5 \u03c4, wall +0.25 d",
                         "t = 4 \u03c4, wall +0.4 d",     "t = 1.25e+03 \u03c4, wall +0.5 d"};
  std::vector<ParticleSnapshot> snaps;
  for (int k = 0; k < 6; ++k)
    snaps.push_back(snapshotOf(p, std::string(names[k]) + "\n" + whens[k], bands, 0.1 * k));
  ParticleFigureOptions opt;
  opt.title = "Packing during and after the wall movement";
  opt.cylinderRadius = 6.0;
  const fs::path png = dir.path() / "strip6.png";
  const ParticleFigureInfo info = renderParticleStrip(snaps, opt, png, &context());
  ASSERT_EQ(info.captions.size(), 6u);
  EXPECT_GE(info.captionFont, 12);
  for (std::size_t k = 0; k < 6; ++k) {
    const PixelBox& b = info.captions[k];
    EXPECT_GE(b.x0, 0);
    EXPECT_LE(b.x1, info.width);
    EXPECT_LE(b.y1, info.height);
    // Ink where the caption is said to be: the box is where the text went.
    const ImageStats inside = inspectPng(png, b);
    EXPECT_FALSE(inside.uniform) << "caption " << k;
    if (k == 0) continue;
    const PixelBox& a = info.captions[k - 1];
    EXPECT_LT(a.x1, b.x0) << "captions " << k - 1 << " and " << k << " overlap";
    // Blank between the two, over the height of both: no glyph strays out of its box.
    const PixelBox gap{a.x1, std::min(a.y0, b.y0), b.x0, std::max(a.y1, b.y1)};
    const ImageStats between = inspectPng(png, gap);
    EXPECT_TRUE(between.uniform) << "ink between captions " << k - 1 << " and " << k;
    EXPECT_GT(between.meanBrightness, 250.0);
  }
}
