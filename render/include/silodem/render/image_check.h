#pragma once
// Pixel checks for rendered figures: a render can succeed and still be wrong (black, uniform,
// empty), so the writer and the tests look at the pixels.

#include <filesystem>
#include <string>
#include <vector>

#include "silodem/render/colour.h"

class vtkImageData;

namespace silodem::render {

// How a pixel is matched against a probe colour.
enum class ColourMatch {
  // Euclidean RGB distance <= tolerance: for flat colours (chart lines, fills, text).
  Exact,
  // Distance from the line through black and the probe, after scaling, <= tolerance, with the
  // scale in [0.3, 1.6]: a shaded sphere keeps its hue but not its brightness.
  Shaded,
};

struct ImageStats {
  int width = 0;
  int height = 0;
  bool uniform = true;             // every pixel within 2 levels of the first one
  Rgb background{};                // the most common colour
  double backgroundFraction = 1.0; // its share of the pixels
  double meanBrightness = 0.0;     // 0..255, mean of r, g, b
  // Share of all pixels matched to each probe colour, in the order given. A pixel counts for
  // at most one probe: the nearest that matches.
  std::vector<double> fractions;
};

// Reads a PNG (vtkPNGReader). Throws RenderError if it cannot be read.
ImageStats inspectPng(const std::filesystem::path& png, const std::vector<Rgb>& probes = {},
                      double tolerance = 40.0, ColourMatch match = ColourMatch::Exact);

// A rectangle of pixels: columns [x0, x1) and rows [y0, y1), rows counted from the bottom as
// VTK image data are (a PNG file counts them from the top).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// inspectPng over `box` only (clipped to the image): e.g. whether the marker drawn at a known
// data point has its colour. width and height are those of the clipped box; a box outside the
// image gives 0 x 0.
ImageStats inspectPng(const std::filesystem::path& png, const PixelBox& box, const std::vector<Rgb>& probes = {},
                      double tolerance = 40.0, ColourMatch match = ColourMatch::Exact);

// Same on an image in memory: 3 or 4 unsigned-char components (alpha ignored).
ImageStats inspectImage(vtkImageData* image, const std::vector<Rgb>& probes = {},
                        double tolerance = 40.0, ColourMatch match = ColourMatch::Exact);

// Throws RenderError naming `what` when the image is uniform (black, white, anything) or
// essentially empty (under 0.1 % of pixels differ from the background).
void requireDrawn(const ImageStats& stats, const std::string& what);

}  // namespace silodem::render
