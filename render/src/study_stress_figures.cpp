// Stress profiles with the fits the result holds, and friction-mobilisation histograms.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"
#include "silodem/render/histogram_figure.h"
#include "silodem/studies/results/stress_laws.h"

namespace silodem::render::detail {

double StudyFigures::surfaceHeight(const Snapshot& s) {
  if (std::isfinite(s.height)) return s.height;
  double top = -INFINITY;
  for (std::size_t i = 0; i < std::min(s.stress.z.size(), s.stress.sigmaZZ.size()); ++i)
    if (std::isfinite(s.stress.z[i]) && std::isfinite(s.stress.sigmaZZ[i])) top = std::max(top, s.stress.z[i]);
  return std::isfinite(top) ? top : kNaN;
}

const char* StudyFigures::fitName(FitForm form) {
  return form == FitForm::VanelClement ? "Vanel-Clement" : form == FitForm::Reversed ? "reversed Janssen" : "Janssen";
}

Curve StudyFigures::fitCurve(const FitResult& f, FitForm form, double z0, double maxDepth, const Rgb& colour) {
  Curve c;
  c.colour = colour;
  c.line = form == FitForm::VanelClement ? LineStyle::Dashed
           : form == FitForm::Reversed   ? LineStyle::DashDot
                                         : LineStyle::Dotted;
  c.lineWidth = 2.5f;
  const double fz0 = std::isfinite(f.z0) ? f.z0 : z0;
  const double rho = f.rho, l = f.l, a = f.a;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    const double depth = maxDepth * i / n;
    const double fitDepth = depth + (fz0 - z0);
    // The fits are made with g = 1 (the unit of acceleration).
    const double s = form == FitForm::VanelClement ? studies::vanelClementStress(fitDepth, rho, 1.0, a, l)
                     : form == FitForm::Reversed   ? studies::reversedJanssenStress(fitDepth, rho, 1.0, l)
                                                   : studies::janssenStress(fitDepth, rho, 1.0, l);
    c.x.push_back(depth);
    c.y.push_back(s);
  }
  return c;
}

std::string StudyFigures::fitText(const FitResult& f, FitForm form) {
  if (!f.ok) return std::string(fitName(form)) + " fit failed" + (f.reason.empty() ? "" : " (" + f.reason + ")");
  std::string t = std::string(fitName(form)) + ": l = " + fmt(f.l) + " d";
  if (form == FitForm::VanelClement) t += ", a = " + fmt(f.a) + " d";
  t += ", " + kKappa + " = " + fmt(f.kappa);
  return t;
}

bool StudyFigures::drawn(const Snapshot& s, FitForm form) {
  return form != FitForm::Reversed || s.bestFit == s.janssenReversed.model;
}

void StudyFigures::stressFigure(const std::vector<const Snapshot*>& all, const std::string& file, const std::string& title,
                  const std::string& section) {
  std::vector<const Snapshot*> snaps;
  for (const Snapshot* s : all)
    if (!s->stress.z.empty() && !s->stress.sigmaZZ.empty()) snaps.push_back(s);
  if (snaps.empty()) {
    note(title + ": no stress profiles");
    return;
  }
  std::vector<const Snapshot*> shown;
  for (std::size_t i : pickEvenly(snaps.size(), 10)) shown.push_back(snaps[i]);

  std::vector<Curve> curves, fits;
  bool anyJanssen = false, anyVC = false, anyReversed = false;
  std::string fitNotes;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const Snapshot& s = *shown[k];
    const double z0 = surfaceHeight(s);
    if (!std::isfinite(z0)) continue;
    Curve data;
    data.label = s.label.empty() ? "snapshot " + std::to_string(k + 1) : s.label;
    data.colour = orderedColour(k, shown.size());
    double maxDepth = 0.0;
    for (std::size_t i = 0; i < std::min(s.stress.z.size(), s.stress.sigmaZZ.size()); ++i) {
      data.x.push_back(z0 - s.stress.z[i]);
      data.y.push_back(s.stress.sigmaZZ[i]);
      if (std::isfinite(data.x.back()) && std::isfinite(data.y.back())) maxDepth = std::max(maxDepth, data.x.back());
    }
    curves.push_back(data);
    for (const FitForm form : {FitForm::Janssen, FitForm::VanelClement, FitForm::Reversed}) {
      const FitResult& f = form == FitForm::VanelClement ? s.vanelClement
                           : form == FitForm::Reversed   ? s.janssenReversed
                                                         : s.janssen;
      if (!drawn(s, form)) continue;
      fitNotes += (fitNotes.empty() ? "" : "; ") + data.label + ": " + fitText(f, form) +
                  (s.bestFit == f.model ? " (best fit)" : "");
      if (!f.ok || maxDepth <= 0.0) continue;
      fits.push_back(fitCurve(f, form, z0, maxDepth, *data.colour));
      (form == FitForm::VanelClement ? anyVC : form == FitForm::Reversed ? anyReversed : anyJanssen) = true;
    }
  }
  if (!anyFinitePoint(curves)) {
    note(title + ": the stress profiles hold no finite values");
    return;
  }
  curves.insert(curves.end(), fits.begin(), fits.end());
  const Rgb grey{90, 90, 90};
  if (anyJanssen) curves.push_back(Curve{"Janssen fit", {}, {}, grey, LineStyle::Dotted, Marker::None, 2.5f, true});
  if (anyVC) curves.push_back(Curve{"Vanel-Clement fit", {}, {}, grey, LineStyle::Dashed, Marker::None, 2.5f, true});
  if (anyReversed)
    curves.push_back(Curve{"reversed Janssen fit", {}, {}, grey, LineStyle::DashDot, Marker::None, 2.5f, true});

  PlotFrame f;
  f.title = title;
  f.xLabel = "depth z0 - z (d)";
  f.yLabel = kSigmaZZ + " (" + kStressUnit + ")";
  f.xMin = 0.0;
  const std::string caption = "Vertical stress " + kSigmaZZ + " against depth below the surface z0 (virial slabs)"
                              ", one curve a snapshot; fits where they converged: Janssen dotted, Vanel-Clement "
                              "dashed, reversed Janssen (wall friction pointing down) dash-dotted where it fits "
                              "better than Janssen, in the colour of their snapshot. " +
                              (fitNotes.empty() ? std::string() : fitNotes + ".");
  figure(file, section, caption, [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
}

bool StudyFigures::hasZeta(const Snapshot& s) { return s.zeta.binEdges.size() >= 2; }

void StudyFigures::zetaFigure(const Snapshot& s, const std::string& file, const std::string& title, const std::string& section) {
  if (!hasZeta(s)) {
    note(title + ": no zeta histograms");
    return;
  }
  const studies::ZetaResult& z = s.zeta;
  std::vector<HistogramSeries> series{
      {"bulk", z.binEdges, asDoubles(z.bulk), paletteColour(0), LineStyle::Solid},
      {"wall", z.binEdges, asDoubles(z.wall), paletteColour(1), LineStyle::Dashed},
      {"wall top", z.binEdges, asDoubles(z.wallTop), paletteColour(2), LineStyle::DashDot}};
  HistogramOptions o;
  o.normalise = true;
  o.frame.title = title;
  o.frame.xLabel = sym("\u03b6 = F_t / (\u03bc F_n) (1)", "zeta = F_t / (mu F_n) (1)");
  o.frame.yLabel = "fraction of contacts (1)";
  std::string caption = "Mobilisation of friction " + sym("\u03b6", "zeta") +
                        " = F_t / (mu F_n) per contact, as a fraction of the contacts of each region: bulk (solid), "
                        "particle-wall in the middle of the pile (dashed) and particle-wall near the top "
                        "(dash-dot); " + sym("\u03b6", "zeta") + " = 1 is the Coulomb limit.";
  if (std::isfinite(z.coulombBulk) || std::isfinite(z.coulombWall))
    caption += " Fraction at the limit: bulk " + fmt(z.coulombBulk) + ", wall " + fmt(z.coulombWall) +
               ", wall top " + fmt(z.coulombWallTop) + ".";
  figure(file, section, caption, [&](const fs::path& png) { renderHistogram(series, o, png, &gl()); });
}

}  // namespace silodem::render::detail
