// Axis ticks placed by hand: VTK 9.1 packs its own by a fixed count, and their labels collide.
#include "chart_ticks.h"

#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "number_text.h"
#include "text_style.h"

namespace silodem::render::detail {

void niceTicks(vtkAxis* axis, double lo, double hi, double pixels, int font, bool horizontal) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return;
  // Fewer ticks until their labels fit: VTK 9.1 packs them by a fixed count and they collide.
  for (int wanted = 10; wanted >= 2; --wanted) {
    const double raw = (hi - lo) / wanted;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10.0 * p;
    for (double m : {1.0, 2.0, 2.5, 5.0})
      if (m * p >= raw * (1 - 1e-9)) {
        step = m * p;
        break;
      }
    std::vector<double> ticks;
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
      ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    vtkNew<vtkDoubleArray> positions;
    vtkNew<vtkStringArray> labels;
    std::size_t longest = 0;
    const std::vector<std::string> texts = tickLabels(ticks, step);
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      positions->InsertNextValue(ticks[i]);
      labels->InsertNextValue(texts[i]);
      longest = std::max(longest, texts[i].size());
    }
    const double count = double(positions->GetNumberOfTuples());
    const double need = horizontal ? count * (0.62 * font * longest + 1.2 * font) : count * 2.0 * font;
    if (need <= pixels || wanted == 2) {
      axis->SetCustomTickPositions(positions, labels);
      return;
    }
  }
}

namespace {

// "10⁻³" (or "1e-3" without a font that has superscripts).
std::string powerOfTen(int k) {
  if (sym("\u2070", "").empty()) return "1e" + std::to_string(k);
  static const char* kDigits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                  "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string out = "10";
  if (k < 0) out += "\u207b";
  for (char c : std::to_string(std::abs(k))) out += kDigits[c - '0'];
  return out;
}

}  // namespace

void logTicks(vtkAxis* axis, double lo, double hi, double pixels, int font, bool horizontal, double from) {
  if (!(lo > 0.0) || !(hi > lo) || !std::isfinite(hi)) return;
  const double llo = std::log10(lo), lhi = std::log10(hi), eps = 1e-9 * (lhi - llo);
  const double lfrom = from > lo ? std::log10(from) : llo;
  const int kLo = static_cast<int>(std::floor(llo)), kHi = static_cast<int>(std::ceil(lhi));
  struct Tick {
    double at;  // log10 of the value: VTK keeps a log axis' ticks in log space
    int mantissa, decade;
  };
  std::vector<Tick> ticks;
  for (int k = kLo; k <= kHi; ++k)
    for (int m = 1; m <= 9; ++m) {
      const double at = std::log10(m) + k;
      if (at >= lfrom - eps && at <= lhi + eps) ticks.push_back({at, m, k});
    }
  // Label sets from the densest: 1-2-5 of every decade, then every decade, every second, ...
  struct Choice {
    bool oneTwoFive;
    int everyDecades;
  };
  std::vector<Choice> choices{{true, 1}};
  for (int n : {1, 2, 3, 4, 5, 10}) choices.push_back({false, n});
  std::vector<std::string> labels(ticks.size());
  for (const Choice& choice : choices) {
    auto labelled = [&](const Tick& t) {
      if (choice.oneTwoFive) return t.mantissa == 1 || t.mantissa == 2 || t.mantissa == 5;
      return t.mantissa == 1 && ((t.decade % choice.everyDecades) + choice.everyDecades) % choice.everyDecades == 0;
    };
    bool plain = true;
    for (const Tick& t : ticks)
      if (labelled(t)) plain = plain && t.decade >= -3 && t.decade < 4;
    if (choice.oneTwoFive && !plain) continue;  // "2 x 10^-5" labels would be too long
    std::size_t count = 0;
    bool fits = true;
    double lastAt = 0.0;
    std::size_t lastLength = 0;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      labels[i].clear();
      if (!labelled(ticks[i])) continue;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", ticks[i].mantissa * std::pow(10.0, ticks[i].decade));
      labels[i] = plain ? std::string(buf) : powerOfTen(ticks[i].decade);
      const double at = pixels * (ticks[i].at - llo) / (lhi - llo);
      const std::size_t length = plain ? labels[i].size() : std::to_string(ticks[i].decade).size() + 2;
      const double need = horizontal ? 0.31 * font * (length + lastLength) + 0.8 * font : 1.5 * font;
      if (count > 0 && at - lastAt < need) fits = false;
      lastAt = at;
      lastLength = length;
      ++count;
    }
    if ((fits && count >= 2) || &choice == &choices.back()) break;
  }
  vtkNew<vtkDoubleArray> positions;
  vtkNew<vtkStringArray> texts;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    // The caller labels `from` itself (e.g. "0" under the data): no label just above it.
    if (lfrom > llo && !horizontal && pixels * (ticks[i].at - lfrom) / (lhi - llo) < 1.5 * font) labels[i].clear();
    positions->InsertNextValue(ticks[i].at);
    texts->InsertNextValue(labels[i]);
  }
  axis->SetCustomTickPositions(positions, texts);
}

}  // namespace silodem::render::detail
