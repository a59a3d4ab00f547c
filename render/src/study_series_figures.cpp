// The time series of a wall run, and its displacement histograms and maps.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"
#include "silodem/render/histogram_figure.h"
#include "silodem/render/image_map_figure.h"

namespace silodem::render::detail {

std::vector<Curve> StudyFigures::byPhase(const SeriesResult& se, const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (se.phase.size() < n) return {Curve{"along the run", x, y, paletteColour(0), LineStyle::Solid}};
  Curve move{"wall moving", {}, {}, paletteColour(0), LineStyle::Solid};
  Curve relax{"relaxation", {}, {}, paletteColour(1), LineStyle::Solid, Marker::Circle};
  for (std::size_t i = 0; i < n; ++i) {
    Curve& c = se.phase[i] == "relax" ? relax : move;
    if (&c == &relax && relax.x.empty() && !move.x.empty()) {
      relax.x.push_back(move.x.back());
      relax.y.push_back(move.y.back());
    }
    c.x.push_back(x[i]);
    c.y.push_back(y[i]);
  }
  std::vector<Curve> out;
  if (!move.x.empty()) out.push_back(move);
  if (!relax.x.empty()) out.push_back(relax);
  return out;
}

void StudyFigures::seriesFigures(const WallRunResult& r, const std::string& prefix, const std::string& name, const std::string& section) {
  const SeriesResult& se = r.series;
  bool haveDistance = false;
  for (double v : se.wallDistance) haveDistance = haveDistance || std::isfinite(v);
  const std::vector<double>& x = haveDistance ? se.wallDistance : se.time;
  const std::string xLabel = haveDistance ? "wall displacement (d)" : "time (" + kTau + ")";
  struct Plot {
    const std::vector<double>& y;
    const char* file;
    std::string title, yLabel, caption;
    double Snapshot::*atSnapshot;
  };
  const std::vector<Plot> plots{
      {se.apparentMass, "apparent-mass.png", "Apparent mass, " + name, "apparent mass (1)",
       "Apparent mass (load on the base over the weight of the mobile particles) along the wall movement and the "
       "relaxation after it",
       &Snapshot::apparentMass},
      {se.saturationStress, "saturation-stress.png", "Saturation stress, " + name,
       kSigmaZZ + " saturation (" + kStressUnit + ")",
       "Saturation stress (the depth-independent " + kSigmaZZ + " deep in the pile) along the wall movement and "
       "the relaxation after it",
       &Snapshot::saturationStress}};
  for (const Plot& p : plots) {
    std::vector<Curve> curves = byPhase(se, x, p.y);
    Curve marks{"snapshots", {}, {}, Rgb{40, 40, 40}, LineStyle::None, Marker::Circle};
    for (const Snapshot& s : r.snapshots) {
      marks.x.push_back(haveDistance ? s.wallDistance : s.time);
      marks.y.push_back(s.*p.atSnapshot);
    }
    std::size_t finite = 0;
    for (std::size_t i = 0; i < std::min(x.size(), p.y.size()); ++i)
      finite += std::isfinite(x[i]) && std::isfinite(p.y[i]);
    if (finite == 0) {
      note(p.title + ": no series data");
      continue;
    }
    PlotFrame f;
    f.title = p.title;
    f.xLabel = xLabel;
    f.yLabel = p.yLabel;
    const std::string caption = p.caption + (haveDistance ? ", against the wall's displacement (the relaxation "
                                                            "stays at the final displacement)" : ", against time") +
                                "; dots: the snapshots.";
    curves.push_back(marks);
    figure(prefix + p.file, section, caption, [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
  }
  // Kinetic energy on a log axis: shows when the packing is quiescent again.
  const std::vector<Curve> ke = byPhase(se, se.time, se.kineticEnergy);
  std::size_t positive = 0;
  for (std::size_t i = 0; i < std::min(se.time.size(), se.kineticEnergy.size()); ++i)
    positive += std::isfinite(se.time[i]) && se.kineticEnergy[i] > 0.0;
  if (positive > 1) {
    PlotFrame f;
    f.title = "Kinetic energy, " + name;
    f.xLabel = "time (" + kTau + ")";
    f.yLabel = "kinetic energy per particle (mgd)";
    f.logY = true;
    figure(prefix + "kinetic-energy.png", section,
           "Kinetic energy per mobile particle against time (log scale), during the wall movement and "
           "the relaxation after it.",
           [&](const fs::path& png) { renderLinePlot(ke, f, png, &gl()); });
  }
}

void StudyFigures::displacementFigures(const DisplacementResult& d, const std::string& prefix, const std::string& name,
                         const std::string& section) {
  const std::string what = d.label.empty() ? "displacement" : d.label;
  const std::string span = (d.from.empty() && d.to.empty()) ? "" : " (" + d.from + kArrow + d.to + ")";
  const std::string chosen = describeSelection(d);
  const std::string selection = chosen.empty() ? "" : " Particles selected by: " + chosen + ".";
  bool anyCount = false;
  for (int64_t c : d.histogramCounts) anyCount = anyCount || c > 0;
  if (d.histogramEdges.size() >= 2 && anyCount) {
    HistogramOptions o;
    o.frame.title = kDeltaZ + " during " + what + span + ", " + name;
    o.frame.xLabel = kDeltaZ + " (d)";
    o.frame.yLabel = "particles (1)";
    HistogramSeries h{what, d.histogramEdges, asDoubles(d.histogramCounts), paletteColour(what == "relaxation" ? 2 : 0)};
    figure(prefix + "dz-" + slug(what) + "-hist.png", section,
           "Histogram of the vertical displacement " + kDeltaZ + " of the particles during the " + what + span +
               "." + selection,
           [&](const fs::path& png) { renderHistogram({h}, o, png, &gl()); });
  } else {
    note(name + ", " + what + ": no displacement histogram");
  }
  bool anyValue = false;
  for (const auto& row : d.meanDz)
    for (double v : row) anyValue = anyValue || std::isfinite(v);
  if (d.rEdges.size() >= 2 && d.zEdges.size() >= 2 && anyValue) {
    ImageMapOptions o;
    o.frame.title = "Mean " + kDeltaZ + " during " + what + ", " + name;
    o.frame.xLabel = "r (d)";
    o.frame.yLabel = "initial z (d)";
    o.colourBarLabel = "mean " + kDeltaZ + " (" + "d" + ")";
    o.colours = MapColours::Diverging;  // same meaning in every map: red up, white still, blue down
    GridMap m{d.rEdges, d.zEdges, d.meanDz};
    for (auto& row : m.values)  // keep NaN for empty bins, whatever the JSON had
      for (double& v : row)
        if (!std::isfinite(v)) v = kNaN;
    figure(prefix + "dz-" + slug(what) + "-map.png", section,
           "Mean vertical displacement " + kDeltaZ + " during the " + what + span +
               ", over bins of distance r from the axis and height z; grey: bins without particles; red up, "
               "white still, blue down (symmetric colour scale)." + selection,
           [&](const fs::path& png) { renderImageMap(m, o, png, &gl()); });
  } else {
    note(name + ", " + what + ": no displacement map");
  }
}

}  // namespace silodem::render::detail
