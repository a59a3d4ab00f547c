#pragma once
// The packing seen like the paper's Fig. 1: cut in half by a vertical plane through the cylinder
// axis, looking at the cut face, base / band(s) / other particles in their own colours, the side
// wall drawn lightly. One snapshot per PNG, or several side by side in a strip.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "silodem/render/colour.h"
#include "silodem/render/image_check.h"

namespace silodem::render {

class OffscreenContext;

// Particle categories: a per-particle int.
namespace particle_category {
inline constexpr int kRest = 0;       // mobile, in no band
inline constexpr int kBase = 1;       // immobile particles of the rough base
inline constexpr int kFirstBand = 2;  // band k is kFirstBand + k
}  // namespace particle_category

// One snapshot: particle centres and radii (d) as structure of arrays, one category each.
struct ParticleSnapshot {
  std::string label;  // drawn above the panel, e.g. "t = 500 tau, wall +5 d"
  std::vector<double> x, y, z, radius;
  std::vector<int> category;  // missing or out-of-range entries count as kRest
};

// Categories as in the paper: immobile -> base; else band k when z_initial lies in
// bands[k] = [low, high) (the first band that matches); else rest.
std::vector<int> categorize(const std::vector<double>& zInitial, const std::vector<int>& immobile,
                            const std::vector<std::pair<double, double>>& bands);

struct ParticleFigureOptions {
  std::string title;
  double cylinderRadius = 0.0;  // d; <= 0: from the particles' largest distance to the axis
  // Legend text and colour per band; defaults "band k" and particle_colours::kBands.
  std::vector<std::string> bandNames;
  std::vector<Rgb> bandColours;
  std::string restName = "other mobile";
  std::string baseName = "base (fixed)";
  Rgb rest = particle_colours::kRest;
  Rgb base = particle_colours::kBase;
  // Particles with y <= cutY are drawn; the camera looks from +y at the cut face.
  double cutY = 0.0;
  // Common vertical range of the panels (d); NaN: from the particles.
  double zMin = std::numeric_limits<double>::quiet_NaN();
  double zMax = std::numeric_limits<double>::quiet_NaN();
  // Image size; 0 = automatic from the packing's aspect: a single panel is 1600 px tall,
  // a strip 1600 px wide.
  int width = 0;
  int height = 0;
};

// What was drawn: for tests and captions.
struct ParticleFigureInfo {
  int width = 0, height = 0;
  std::size_t drawn = 0;                  // particles in the cut half, all panels
  std::vector<std::size_t> perCategory;   // drawn per category index (0 rest, 1 base, 2.. bands)
  // Each panel's caption as drawn: the box its text covers, and the one font size of them all.
  // Long captions are wrapped after commas and set smaller to fit over their panel.
  std::vector<PixelBox> captions;
  int captionFont = 0;
};

// Throws RenderError if the picture cannot be made. Empty snapshots draw an empty panel with
// its label (the walls and axis still show).
ParticleFigureInfo renderParticles(const ParticleSnapshot& snapshot, const ParticleFigureOptions& options,
                                   const std::filesystem::path& png, OffscreenContext* context = nullptr);

ParticleFigureInfo renderParticleStrip(const std::vector<ParticleSnapshot>& snapshots,
                                       const ParticleFigureOptions& options,
                                       const std::filesystem::path& png,
                                       OffscreenContext* context = nullptr);

}  // namespace silodem::render
