#pragma once
// 8-bit RGB colours and the palette every figure draws its curves from.

#include <array>
#include <cstddef>

namespace silodem::render {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  // VTK wants doubles in [0, 1].
  std::array<double, 3> unit() const { return {r / 255.0, g / 255.0, b / 255.0}; }
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

// Colour-blind-safe qualitative palette (Okabe-Ito, without yellow, which vanishes on white);
// cycles for i beyond its length.
Rgb paletteColour(std::size_t i);

// Particle categories, after the paper's Fig. 1 (colour version): rest red, base blue, band green.
namespace particle_colours {
inline constexpr Rgb kRest{200, 45, 40};
inline constexpr Rgb kBase{35, 65, 170};
// Bands beyond the first take the next of these.
inline constexpr std::array<Rgb, 4> kBands{{{40, 165, 60}, {240, 150, 0}, {150, 60, 180}, {0, 170, 200}}};
}  // namespace particle_colours

// Pixels drawn by the figures for "no data" (NaN bins) and for the silo wall.
inline constexpr Rgb kNeutralGrey{170, 170, 170};

}  // namespace silodem::render
