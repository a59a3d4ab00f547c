// Headline numbers against the wall speed, for the sweeps.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"

namespace silodem::render::detail {

void StudyFigures::sweepFigures() {
  struct Point {
    double speed;
    const RunSummary* run;
  };
  std::vector<Point> up, down;
  for (const RunSummary& s : result_.summaries) {
    const double v = s.wallVelocity;
    if (!std::isfinite(v) || v == 0.0) continue;
    (v > 0 ? up : down).push_back({std::abs(v), &s});
  }
  if (up.empty() && down.empty()) return;
  for (auto* side : {&up, &down})
    std::sort(side->begin(), side->end(), [](const Point& a, const Point& b) { return a.speed < b.speed; });
  const bool both = !up.empty() && !down.empty();
  auto curve = [&](const std::vector<Point>& pts, double RunSummary::*q, const std::string& label, std::size_t colour,
                   LineStyle line, Marker marker) {
    Curve c{label, {}, {}, paletteColour(colour), line, marker};
    for (const Point& p : pts) {
      c.x.push_back(p.speed);
      c.y.push_back(p.run->*q);
    }
    return c;
  };
  auto sideName = [&](bool isUp) { return both ? (isUp ? " (upward)" : " (downward)") : std::string(); };
  const std::string section = "Wall-speed sweep";
  const std::string speed = "|v_s| (d/" + kTau + ")";

  struct One {
    const char* file;
    double RunSummary::*q;
    std::string title, yLabel, caption;
  };
  for (const One& one : {One{"sweep-l.png", &RunSummary::finalL, "Janssen length after relaxation", "l (d)",
                             "Janssen length l of the relaxed packing against the wall speed (log axis)."},
                         One{"sweep-kappa.png", &RunSummary::finalKappa, "Janssen " + kKappa + " after relaxation",
                             kKappa + " (1)",
                             "Fraction of the weight carried by the walls, " + kKappa + " = R / (2 mu_w l), of the "
                             "relaxed packing against the wall speed (log axis)."}}) {
    std::vector<Curve> curves;
    if (!up.empty()) curves.push_back(curve(up, one.q, "upward", 0, LineStyle::Solid, Marker::Circle));
    if (!down.empty()) curves.push_back(curve(down, one.q, "downward", 1, LineStyle::Dashed, Marker::Square));
    if (!anyFinitePoint(curves)) {
      note(std::string(one.file) + ": no values in the summary");
      continue;
    }
    PlotFrame f;
    f.title = one.title;
    f.xLabel = speed;
    f.yLabel = one.yLabel;
    f.logX = true;
    figure(one.file, section, one.caption, [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
  }
  std::vector<Curve> sat;
  for (const bool isUp : {true, false}) {
    const auto& pts = isUp ? up : down;
    if (pts.empty()) continue;
    sat.push_back(curve(pts, &RunSummary::minSaturationStress, "minimum" + sideName(isUp), isUp ? 0 : 2,
                        LineStyle::Solid, Marker::Circle));
    sat.push_back(curve(pts, &RunSummary::finalSaturationStress, "final" + sideName(isUp), isUp ? 1 : 3,
                        LineStyle::Dashed, Marker::Square));
  }
  if (!anyFinitePoint(sat)) {
    note("sweep-saturation.png: no values in the summary");
    return;
  }
  PlotFrame f;
  f.title = "Saturation stress against wall speed";
  f.xLabel = speed;
  f.yLabel = kSigmaZZ + " saturation (" + kStressUnit + ")";
  f.logX = true;
  figure("sweep-saturation.png", section,
         "Minimum saturation stress reached during the wall movement, and the saturation stress of the relaxed "
         "packing, against the wall speed (log axis).",
         [&](const fs::path& png) { renderLinePlot(sat, f, png, &gl()); });
}

}  // namespace silodem::render::detail
