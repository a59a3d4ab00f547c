#pragma once
// Image map of a value on a 2D grid (e.g. mean delta z over (r, z) bins) with axes and a
// colour bar; empty bins (NaN) are drawn in a neutral grey.

#include <filesystem>
#include <string>
#include <vector>

#include "silodem/render/plot_frame.h"

namespace silodem::render {

class OffscreenContext;

struct GridMap {
  std::vector<double> xEdges;  // columns + 1 increasing edges (e.g. r, d)
  std::vector<double> yEdges;  // rows + 1 increasing edges (e.g. z, d)
  // values[row][column]: rows over y, columns over x; NaN where a bin is empty.
  std::vector<std::vector<double>> values;
};

enum class MapColours {
  Auto,        // Diverging when the values take both signs, else Sequential
  Diverging,   // blue - white - red, symmetric about zero (signed motion)
  Sequential,  // viridis
};

struct ImageMapOptions {
  PlotFrame frame;
  std::string colourBarLabel;  // with the unit, e.g. "mean delta z (d)"
  MapColours colours = MapColours::Auto;
};

// Writes the map to `png`. The bins are drawn uniform between the first and last edges (the
// schema's edges are uniform). A grid with no finite value is drawn as an empty frame with a
// "no data" note. Throws RenderError if the picture cannot be made.
void renderImageMap(const GridMap& map, const ImageMapOptions& options,
                    const std::filesystem::path& png, OffscreenContext* context = nullptr);

}  // namespace silodem::render
