// Headline numbers against the wall speed, and the series against the wall distance, over the
// replicas: means with their standard errors (error bars and bands; none with one replica).
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"

namespace silodem::render::detail {

namespace {

std::string replicaNote(int k) {
  return k > 1 ? " Means over " + std::to_string(k) + " replicas (independent packings); bars: one standard error."
               : " One replica: no uncertainty is drawn.";
}

}  // namespace

void StudyFigures::sweepFigures() {
  struct Point {
    double speed;
    const studies::SpeedSummary* at;
  };
  std::vector<Point> up, down;
  for (const studies::SpeedSummary& s : result_.speeds) {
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
      const studies::ReplicaStat& s = (*p.at)[q];
      c.x.push_back(p.speed);
      c.y.push_back(s.mean);
      c.yErr.push_back(s.sem);
    }
    return c;
  };
  auto sideName = [&](bool isUp) { return both ? (isUp ? " (upward)" : " (downward)") : std::string(); };
  const std::string& section = kSweepSection;
  const std::string speed = "|v_s| (d/" + kTau + ")";
  const std::string replicas = replicaNote(result_.replicas);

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
    figure(one.file, section, one.caption + replicas,
           [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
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
  } else {
    PlotFrame f;
    f.title = "Saturation stress against wall speed";
    f.xLabel = speed;
    f.yLabel = kSigmaZZ + " saturation (" + kStressUnit + ")";
    f.logX = true;
    figure("sweep-saturation.png", section,
           "Minimum saturation stress reached during the wall movement, and the saturation stress of the relaxed "
           "packing, against the wall speed (log axis)." + replicas,
           [&](const fs::path& png) { renderLinePlot(sat, f, png, &gl()); });
  }
  bandFigures();
}

void StudyFigures::bandFigures() {
  struct BandFigure {
    const char* file;
    std::vector<double> studies::SeriesBand::*mean;
    std::vector<double> studies::SeriesBand::*sem;
    std::string title, yLabel, caption;
  };
  const std::string replicas = result_.replicas > 1
                                   ? " Means over " + std::to_string(result_.replicas) +
                                         " replicas; bands: one standard error."
                                   : " One replica: no band is drawn.";
  for (const BandFigure& one :
       {BandFigure{"sweep-apparent-mass.png", &studies::SeriesBand::apparentMassMean, &studies::SeriesBand::apparentMassSem,
               "Apparent mass while the wall moves", "apparent mass (1)",
               "Apparent mass (load on the base over the weight of the mobile particles) against the wall "
               "displacement, one curve per wall speed."},
        BandFigure{"sweep-saturation-series.png", &studies::SeriesBand::saturationMean,
               &studies::SeriesBand::saturationSem, "Saturation stress while the wall moves",
               kSigmaZZ + " saturation (" + kStressUnit + ")",
               "Saturation stress against the wall displacement, one curve per wall speed."}}) {
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < result_.speeds.size() && k < result_.bands.size(); ++k) {
      const studies::SeriesBand& b = result_.bands[k];
      Curve c{result_.speeds[k].label, b.wallDistance, b.*one.mean, orderedColour(k, result_.speeds.size())};
      c.yErr = b.*one.sem;
      c.errorBand = true;
      curves.push_back(std::move(c));
    }
    if (!anyFinitePoint(curves)) continue;
    PlotFrame f;
    f.title = one.title;
    f.xLabel = "wall displacement (d)";
    f.yLabel = one.yLabel;
    figure(one.file, kSweepSection, one.caption + replicas,
           [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
  }
}

}  // namespace silodem::render::detail
