#pragma once
// Fonts for every text in the figures. DejaVu Sans (Debian's fonts-dejavu-core) has the Greek
// letters the labels use (sigma, zeta, delta, kappa); VTK's built-in Arial does not, so labels
// fall back to spelled-out ASCII when DejaVu is missing.

#include <array>
#include <string>

class vtkTextProperty;

namespace silodem::render::detail {

// Font sizes in pixels for a figure of this size; the base values suit 1200 x 900.
struct FontSizes {
  int title, axisTitle, axisLabels, legend;
};
FontSizes fontSizesFor(int width, int height);

void setFont(vtkTextProperty* text, int size, bool bold = false);

// The pixels `s` covers when a vtkTextActor draws it with this property: {xmin, xmax, ymin, ymax}
// around the actor's position (where the property's justification puts the anchor). Measured
// by VTK's own FreeType renderer, so that a layout can keep texts apart; lines split at '\n'.
// All zero for an empty text; throws RenderError when VTK has no FreeType renderer.
std::array<int, 4> textBox(vtkTextProperty* text, const std::string& s);

// `unicode` if the font can draw it, else `ascii`.
std::string sym(const std::string& unicode, const std::string& ascii);

}  // namespace silodem::render::detail
