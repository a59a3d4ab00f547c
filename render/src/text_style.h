#pragma once
// Fonts for every text in the figures. DejaVu Sans (Debian's fonts-dejavu-core) has the Greek
// letters the labels use (sigma, zeta, delta, kappa); VTK's built-in Arial does not, so labels
// fall back to spelled-out ASCII when DejaVu is missing.

#include <string>

class vtkTextProperty;

namespace silodem::render::detail {

// Font sizes in pixels for a figure of this size; the base values suit 1200 x 900.
struct FontSizes {
  int title, axisTitle, axisLabels, legend;
};
FontSizes fontSizesFor(int width, int height);

void setFont(vtkTextProperty* text, int size, bool bold = false);

// `unicode` if the font can draw it, else `ascii`.
std::string sym(const std::string& unicode, const std::string& ascii);

}  // namespace silodem::render::detail
