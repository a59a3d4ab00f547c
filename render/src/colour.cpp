#include "silodem/render/colour.h"

namespace silodem::render {

Rgb paletteColour(std::size_t i) {
  static constexpr std::array<Rgb, 7> kPalette{{
      {0, 114, 178},    // blue
      {213, 94, 0},     // vermilion
      {0, 158, 115},    // bluish green
      {204, 121, 167},  // reddish purple
      {86, 180, 233},   // sky blue
      {230, 159, 0},    // orange
      {60, 60, 60},     // near black
  }};
  return kPalette[i % kPalette.size()];
}

}  // namespace silodem::render
