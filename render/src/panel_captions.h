#pragma once
// Internal: the captions over panels side by side (a strip of snapshots), fitted to the panel
// width so that neighbours never run into each other.

#include <string>
#include <vector>

namespace silodem::render::detail {

struct PanelCaptions {
  std::vector<std::string> texts;  // the captions, with '\n' where they were wrapped
  int font = 0;                    // one size for all, so that the panels read alike
  int lines = 1;                   // of the caption with the most
};

// Every line no wider than `width` pixels in the regular face (text_style.h). In turn, until
// they fit: as given at `font`; in a type up to a fifth smaller; wrapped after commas, as few
// lines as fit, at `font` or smaller down to `minFont`; then at `minFont`, wrapped at spaces too.
// A single word wider than `width` at `minFont` stays too wide.
PanelCaptions fitPanelCaptions(const std::vector<std::string>& captions, double width, int font, int minFont);

}  // namespace silodem::render::detail
