#include "panel_captions.h"

#include <vtkNew.h>
#include <vtkTextProperty.h>

#include <algorithm>

#include "text_style.h"

namespace silodem::render::detail {

namespace {

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::size_t from = 0;
  for (std::size_t at; (at = s.find('\n', from)) != std::string::npos; from = at + 1)
    lines.push_back(s.substr(from, at - from));
  lines.push_back(s.substr(from));
  return lines;
}

std::string trimmed(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

class Measure {
 public:
  double width(const std::string& line, int font) {
    setFont(property_, font);
    const auto box = textBox(property_, line);
    return double(box[1] - box[0]);
  }
  double widest(const std::vector<std::string>& captions, int font) {
    double w = 0.0;
    for (const std::string& c : captions)
      for (const std::string& line : splitLines(c)) w = std::max(w, width(line, font));
    return w;
  }
  // Lines wider than `limit` broken just after `separator` (", " keeps its comma on the line
  // it ends), each new line as long as still fits.
  std::string wrap(const std::string& caption, const std::string& separator, double limit, int font) {
    std::string out;
    for (const std::string& line : splitLines(caption)) {
      std::vector<std::string> kept;
      if (width(line, font) <= limit) {
        kept.push_back(line);
      } else {
        std::string current;
        std::size_t from = 0;
        while (from < line.size()) {
          std::size_t at = line.find(separator, from);
          at = at == std::string::npos ? line.size() : at + separator.size();
          const std::string piece = line.substr(from, at - from);
          from = at;
          if (!trimmed(current).empty() && width(trimmed(current + piece), font) > limit) {
            kept.push_back(trimmed(current));
            current = piece;
          } else {
            current += piece;
          }
        }
        kept.push_back(trimmed(current));
      }
      for (const std::string& k : kept) out += (out.empty() ? "" : "\n") + k;
    }
    return out;
  }

 private:
  vtkNew<vtkTextProperty> property_;
};

}  // namespace

PanelCaptions fitPanelCaptions(const std::vector<std::string>& captions, double width, int font, int minFont) {
  Measure measure;
  minFont = std::min(minFont, font);
  PanelCaptions out{captions, font, 1};
  const int slightlySmaller = std::max(minFont, static_cast<int>(0.8 * font + 0.5));
  auto shrink = [&](int floor) {
    while (out.font > floor && measure.widest(out.texts, out.font) > width) --out.font;
    return measure.widest(out.texts, out.font) <= width;
  };
  if (!shrink(slightlySmaller)) {
    out.font = font;
    for (std::string& t : out.texts) t = measure.wrap(t, ", ", width, font);
    if (!shrink(minFont))
      for (std::string& t : out.texts) t = measure.wrap(t, " ", width, out.font);
  }
  for (const std::string& t : out.texts) out.lines = std::max(out.lines, int(splitLines(t).size()));
  return out;
}

}  // namespace silodem::render::detail
