#include "silodem/render/study_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "number_text.h"
#include "report_html.h"
#include "silodem/render/colour.h"
#include "silodem/render/histogram_figure.h"
#include "silodem/render/image_map_figure.h"
#include "silodem/render/line_plot_figure.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/particle_figure.h"
#include "silodem/render/render_error.h"
#include "silodem/studies/results/stress_laws.h"
#include "snapshot_csv.h"
#include "study_result.h"
#include "text_style.h"
#include "tradeoff_study.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace silodem::render {

namespace {

using namespace detail;
using studies::DisplacementResult;
using studies::FitResult;
using studies::RunSummary;
using studies::SeriesResult;
using studies::SnapshotResult;
using studies::WallRunResult;
using Snapshot = studies::SnapshotResult;

// ---- small formatting helpers -------------------------------------------------------------

std::string signedFmt(double v) { return (std::isfinite(v) && v > 0 ? "+" : "") + fmt(v); }

// File-name safe: letters, digits, '-', '_', '.'; '+' becomes 'p' so that signs survive.
std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_')
      out += c;
    else if (c == '+')
      out += 'p';
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && (out.back() == '_' || out.back() == '.')) out.pop_back();
  return out.empty() ? "x" : out;
}

const std::string kTau = sym("\u03c4", "tau");
const std::string kSigmaZZ = sym("\u03c3_zz", "sigma_zz");
const std::string kDeltaZ = sym("\u03b4z", "delta z");
const std::string kArrow = sym(" \u2192 ", " -> ");
const std::string kKappa = sym("\u03ba", "kappa");
const std::string kStressUnit = sym("mg/d\u00b2", "mg/d^2");

// "t = 500 tau, wall +5 d", or empty when the snapshot has neither.
std::string snapshotWhen(const Snapshot& s) {
  std::string out;
  if (std::isfinite(s.time)) out += "t = " + fmt(s.time) + " " + kTau;
  if (std::isfinite(s.wallDistance))
    out += (out.empty() ? "" : ", ") + std::string("wall ") + signedFmt(s.wallDistance) + " d";
  return out;
}

// Which grains a displacement statistic covers, in words.
std::string describeSelection(const DisplacementResult& d) {
  std::string out;
  if (std::isfinite(d.zInitialMin)) out += "z_initial_min = " + fmt(d.zInitialMin) + " d, ";
  if (std::isfinite(d.zInitialMax)) out += "z_initial_max = " + fmt(d.zInitialMax) + " d, ";
  return out + "particles = " + std::to_string(d.particles);
}

std::string snapshotPanelLabel(const Snapshot& s) {
  const std::string out = s.label.empty() ? "snapshot" : s.label;
  const std::string when = snapshotWhen(s);
  return when.empty() ? out : out + "\n" + when;
}

// Evenly spread indices 0..n-1, at most k of them, first and last kept.
std::vector<std::size_t> pickEvenly(std::size_t n, std::size_t k) {
  std::vector<std::size_t> out;
  if (n == 0 || k == 0) return out;
  if (n <= k) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t idx = k == 1 ? 0 : static_cast<std::size_t>(std::lround(double(i) * (n - 1) / double(k - 1)));
    if (out.empty() || out.back() != idx) out.push_back(idx);
  }
  return out;
}

// Time-ordered curves: distinct palette colours while they last, then a dark-to-light ramp.
Rgb orderedColour(std::size_t i, std::size_t n) {
  if (n <= 7) return paletteColour(i);
  static constexpr double kStops[][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {200, 200, 40}};
  const double t = n > 1 ? double(i) / double(n - 1) * 4.0 : 0.0;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  auto mix = [&](int c) { return static_cast<unsigned char>(kStops[k][c] + f * (kStops[k + 1][c] - kStops[k][c])); };
  return Rgb{mix(0), mix(1), mix(2)};
}

std::vector<double> asDoubles(const std::vector<int64_t>& counts) { return {counts.begin(), counts.end()}; }

bool anyFinitePoint(const std::vector<Curve>& curves) {
  for (const Curve& c : curves)
    for (std::size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i)
      if (std::isfinite(c.x[i]) && std::isfinite(c.y[i])) return true;
  return false;
}

// ---- the session: one study folder ---------------------------------------------------------

class StudyFigures {
 public:
  StudyFigures(const fs::path& dir, const RenderStudyOptions& opt)
      : dir_(dir), figures_(dir / "figures"), opt_(opt) {}

  std::vector<fs::path> run(const json& result) {
    result_ = studyResultFrom(result, dir_ / "result.json");
    std::error_code ec;
    fs::create_directories(figures_, ec);
    if (ec) throw RenderError("cannot create " + figures_.string() + ": " + ec.message());
    chooseBands();
    findCylinderRadius();

    if (result_.packing) packingFigures(result_.packing->snapshot);
    for (std::size_t i = 0; i < result_.runs.size(); ++i) runFigures(result_.runs[i], i);
    sweepFigures();
    if (result_.runs.empty() && result_.study != "pour") note("the result has no runs");
    if (opt_.report) writeTheReport();
    return written_;
  }

 private:
  // Draws one figure; a failure is logged and skipped, never fatal for the others.
  template <class Draw>
  void figure(const std::string& file, const std::string& section, const std::string& caption, Draw draw) {
    const fs::path png = figures_ / file;
    try {
      draw(png);
      written_.push_back(png);
      report_.figures.push_back({"figures/" + file, caption, section});
    } catch (const std::exception& e) {
      note(file + " not drawn: " + e.what());
    }
  }

  void note(const std::string& what) {
    report_.notes.push_back(what);
    if (opt_.log) opt_.log(what);
  }

  OffscreenContext& gl() {
    if (!gl_) gl_ = std::make_unique<OffscreenContext>();
    return *gl_;
  }

  // ---- particles ----

  const ParticleTable* particles(const Snapshot& s) {
    if (s.particlesFile.empty()) return nullptr;
    fs::path p = dir_ / s.particlesFile;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) p = dir_ / "snapshots" / fs::path(s.particlesFile).filename();
    auto it = tables_.find(p.string());
    if (it != tables_.end()) return it->second.size() ? &it->second : nullptr;
    try {
      ParticleTable t = readParticleCsv(p);
      if (t.skippedRows) note(p.filename().string() + ": skipped " + std::to_string(t.skippedRows) + " unreadable rows");
      it = tables_.emplace(p.string(), std::move(t)).first;
    } catch (const std::exception& e) {
      note("snapshot '" + s.label + "': " + e.what());
      it = tables_.emplace(p.string(), ParticleTable{}).first;
    }
    return it->second.size() ? &it->second : nullptr;
  }

  void chooseBands() {
    bands_ = opt_.bands;
    if (bands_.empty()) {
      // One band at 10-25 % of the initial packing's mobile height, like the paper's 5..15 d.
      const Snapshot* first = result_.packing ? &result_.packing->snapshot : nullptr;
      if (!first)
        for (const WallRunResult& r : result_.runs)
          if (!r.snapshots.empty()) {
            first = &r.snapshots.front();
            break;
          }
      if (const ParticleTable* t = first ? particles(*first) : nullptr) {
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < t->size(); ++i)
          if (!t->immobile[i] && std::isfinite(t->zInitial[i])) {
            lo = std::min(lo, t->zInitial[i]);
            hi = std::max(hi, t->zInitial[i]);
          }
        if (hi > lo) {
          const double h = hi - lo;
          const double step = h > 20 ? 1.0 : 0.5;  // round edges for a readable legend
          bands_.push_back({std::round((lo + 0.10 * h) / step) * step, std::round((lo + 0.25 * h) / step) * step});
        }
      }
    }
    for (const auto& [lo, hi] : bands_)
      bandNames_.push_back(fmt(lo) + sym(" \u2264 z\u2080 < ", " <= z0 < ") + fmt(hi) + " d");
  }

  void findCylinderRadius() {
    // The config schema belongs to studies/; look for the usual names rather than depend on it.
    std::function<double(const json&, int)> search = [&](const json& j, int depth) -> double {
      if (!j.is_object() || depth > 4) return kNaN;
      for (const char* key : {"cylinder_radius", "silo_radius", "container_radius", "wall_radius"}) {
        auto it = j.find(key);
        if (it != j.end() && std::isfinite(number(*it))) return number(*it);
      }
      for (const auto& [k, v] : j.items()) {
        const double r = search(v, depth + 1);
        if (std::isfinite(r)) return r;
      }
      return kNaN;
    };
    // studies/ writes the silo radius as config.packing.radius.
    const json& packing = result_.config.is_object() && result_.config.contains("packing") ? result_.config["packing"] : json();
    cylinderRadius_ = packing.is_object() && packing.contains("radius") ? number(packing["radius"]) : kNaN;
    if (!(cylinderRadius_ > 0.0)) cylinderRadius_ = search(result_.config, 0);
  }

  ParticleSnapshot particleSnapshot(const Snapshot& s, const ParticleTable& t) {
    ParticleSnapshot p;
    p.label = snapshotPanelLabel(s);
    p.x = t.x;
    p.y = t.y;
    p.z = t.z;
    p.radius = t.radius;
    p.category = categorize(t.zInitial, t.immobile, bands_);
    return p;
  }

  ParticleFigureOptions particleOptions(const std::string& title) const {
    ParticleFigureOptions o;
    o.title = title;
    o.cylinderRadius = std::isfinite(cylinderRadius_) ? cylinderRadius_ : 0.0;
    o.bandNames = bandNames_;
    return o;
  }

  std::string particleCaption(const std::string& what, std::size_t drawn, std::size_t total) const {
    std::string bands;
    for (std::size_t k = 0; k < bandNames_.size(); ++k)
      bands += (k ? ", " : "") + bandNames_[k];
    return what + " The packing is cut by the vertical plane y = 0 through the cylinder axis and seen from +y, "
           "so that its interior shows (" + std::to_string(drawn) + " of " + std::to_string(total) +
           " particles drawn). Blue: the fixed base; " +
           (bands.empty() ? std::string() : "green and on: particles whose initial height lies in " + bands + "; ") +
           "red: the other mobile particles; thin grey lines: the side wall.";
  }

  void particleFigures(const std::vector<const Snapshot*>& snaps, const std::string& prefix,
                       const std::string& title, const std::string& stripTitle, const std::string& section) {
    if (!opt_.particles) return;
    std::vector<std::pair<const Snapshot*, const ParticleTable*>> loaded;
    for (const Snapshot* s : snaps)
      if (const ParticleTable* t = particles(*s)) loaded.push_back({s, t});
    if (loaded.empty()) {
      if (!snaps.empty()) note(title + ": no particle file could be read; no particle renders");
      return;
    }
    // One vertical range for the whole run, so that heights compare between the pictures.
    double zLo = INFINITY, zHi = -INFINITY;
    for (const auto& [s, t] : loaded)
      for (std::size_t i = 0; i < t->size(); ++i)
        if (std::isfinite(t->z[i]) && std::isfinite(t->radius[i])) {
          zLo = std::min(zLo, t->z[i] - t->radius[i]);
          zHi = std::max(zHi, t->z[i] + t->radius[i]);
        }
    for (const auto& [s, t] : loaded) {
      ParticleFigureOptions o =
          particleOptions(loaded.size() == 1 ? title : title + ": " + (s->label.empty() ? "snapshot" : s->label));
      o.zMin = zLo;
      o.zMax = zHi;
      const ParticleSnapshot ps = particleSnapshot(*s, *t);
      const std::size_t total = t->size();
      std::size_t drawn = 0;
      figure(prefix + "particles-" + slug(s->label) + ".png", section, "", [&](const fs::path& png) {
        drawn = renderParticles(ps, o, png, &gl()).drawn;
      });
      if (!report_.figures.empty() && report_.figures.back().caption.empty())
        report_.figures.back().caption = particleCaption(
            "Snapshot '" + s->label + "'" + (snapshotWhen(*s).empty() ? "" : " (" + snapshotWhen(*s) + ")") + ".",
            drawn, total);
    }
    if (opt_.strips && loaded.size() > 1) {
      std::vector<ParticleSnapshot> panels;
      std::string which;
      for (std::size_t idx : pickEvenly(loaded.size(), std::max<std::size_t>(opt_.maxStripPanels, 2))) {
        panels.push_back(particleSnapshot(*loaded[idx].first, *loaded[idx].second));
        which += (which.empty() ? "" : ", ") + loaded[idx].first->label;
      }
      ParticleFigureOptions o = particleOptions(stripTitle);
      o.zMin = zLo;
      o.zMax = zHi;
      std::size_t drawn = 0, total = 0;
      for (const auto& p : panels) total += p.x.size();
      figure(prefix + "strip.png", section, "", [&](const fs::path& png) {
        drawn = renderParticleStrip(panels, o, png, &gl()).drawn;
      });
      if (!report_.figures.empty() && report_.figures.back().caption.empty())
        report_.figures.back().caption =
            particleCaption("Snapshots side by side (" + which + "), on one vertical scale.", drawn, total);
    }
  }

  // ---- stress profiles ----

  static double surfaceHeight(const Snapshot& s) {
    if (std::isfinite(s.height)) return s.height;
    double top = -INFINITY;
    for (std::size_t i = 0; i < std::min(s.stress.z.size(), s.stress.sigmaZZ.size()); ++i)
      if (std::isfinite(s.stress.z[i]) && std::isfinite(s.stress.sigmaZZ[i])) top = std::max(top, s.stress.z[i]);
    return std::isfinite(top) ? top : kNaN;
  }

  enum class FitForm { Janssen, VanelClement, Reversed };

  static const char* fitName(FitForm form) {
    return form == FitForm::VanelClement ? "Vanel-Clement" : form == FitForm::Reversed ? "reversed Janssen" : "Janssen";
  }

  // A fit curve on the snapshot's depth axis: the fit's own z0 may differ from the height.
  static Curve fitCurve(const FitResult& f, FitForm form, double z0, double maxDepth, const Rgb& colour) {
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

  static std::string fitText(const FitResult& f, FitForm form) {
    if (!f.ok) return std::string(fitName(form)) + " fit failed" + (f.reason.empty() ? "" : " (" + f.reason + ")");
    std::string t = std::string(fitName(form)) + ": l = " + fmt(f.l) + " d";
    if (form == FitForm::VanelClement) t += ", a = " + fmt(f.a) + " d";
    t += ", " + kKappa + " = " + fmt(f.kappa);
    return t;
  }

  // The reversed form is drawn only where the result names it the best fit (after a downward
  // wall movement); elsewhere it is a poor fit nobody asked to see.
  static bool drawn(const Snapshot& s, FitForm form) {
    return form != FitForm::Reversed || s.bestFit == s.janssenReversed.model;
  }

  void stressFigure(const std::vector<const Snapshot*>& all, const std::string& file, const std::string& title,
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

  // ---- contact mobilisation ----

  static bool hasZeta(const Snapshot& s) { return s.zeta.binEdges.size() >= 2; }

  void zetaFigure(const Snapshot& s, const std::string& file, const std::string& title, const std::string& section) {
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

  // ---- figure groups ----

  void packingFigures(const Snapshot& s) {
    const std::string section = "Initial packing";
    particleFigures({&s}, "packing-", "Initial packing", "Initial packing", section);
    stressFigure({&s}, "packing-stress.png", "Vertical stress, initial packing", section);
    if (hasZeta(s)) zetaFigure(s, "packing-zeta.png", "Friction mobilisation, initial packing", section);
  }

  void runFigures(const WallRunResult& r, std::size_t index) {
    const std::string name = r.label.empty() ? "run " + std::to_string(index + 1) : r.label;
    const std::string prefix = "run" + std::to_string(index) + "-" + slug(r.label) + "-";
    const std::string section = "Run " + name;
    std::vector<const Snapshot*> snaps;
    for (const Snapshot& s : r.snapshots) snaps.push_back(&s);

    particleFigures(snaps, prefix, name, "Packing during and after the wall movement, " + name, section);
    stressFigure(snaps, prefix + "stress.png", "Vertical stress, " + name, section);
    seriesFigures(r, prefix, name, section);
    for (const DisplacementResult& d : r.displacements) displacementFigures(d, prefix, name, section);

    std::vector<std::string> wanted = opt_.zetaSnapshots;
    if (wanted.empty()) {
      for (const char* l : {"start", "stop", "relaxed"})
        for (const Snapshot& s : r.snapshots)
          if (s.label == l && hasZeta(s)) wanted.push_back(l);
      if (wanted.empty())
        for (const Snapshot& s : r.snapshots)
          if (hasZeta(s)) wanted.push_back(s.label);
    }
    for (const std::string& label : wanted)
      for (const Snapshot& s : r.snapshots)
        if (s.label == label)
          zetaFigure(s, prefix + "zeta-" + slug(label) + ".png", "Friction mobilisation, " + name + ", " + label, section);
  }

  // The series as two curves, wall moving and relaxation, when the phases are known (the
  // relaxation shares its first point with the end of the movement, so the curves join).
  static std::vector<Curve> byPhase(const SeriesResult& se, const std::vector<double>& x, const std::vector<double>& y) {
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

  void seriesFigures(const WallRunResult& r, const std::string& prefix, const std::string& name, const std::string& section) {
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

  void displacementFigures(const DisplacementResult& d, const std::string& prefix, const std::string& name,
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

  void sweepFigures() {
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

  // ---- report ----

  static std::vector<std::string> row(const std::string& name, double value, const char* unit) {
    return {name, fmt(value, 4), unit};
  }

  // The headline rows of the initial packing: its stress, height, apparent mass and fits.
  static std::vector<std::vector<std::string>> initialRows(const Snapshot& s) {
    std::vector<std::vector<std::string>> rows{row("saturation_stress", s.saturationStress, "mg/d^2"),
                                               row("height", s.height, "d"),
                                               row("apparent_mass", s.apparentMass, "1")};
    for (const FitResult* f : {&s.janssen, &s.vanelClement}) {
      const std::string p = f == &s.janssen ? "janssen." : "vanel_clement.";
      rows.push_back({p + "ok", f->ok ? "yes" : "no", ""});
      if (!f->ok) {
        rows.push_back({p + "reason", f->reason, ""});
        continue;
      }
      rows.push_back(row(p + "l", f->l, "d"));
      rows.push_back(row(p + "kappa", f->kappa, "1"));
      if (f == &s.vanelClement) rows.push_back(row(p + "a", f->a, "d"));
      rows.push_back(row(p + "rms_residual", f->rmsResidual, "mg/d^2"));
    }
    rows.push_back({"best_fit", s.bestFit, ""});
    return rows;
  }

  void writeTheReport() {
    Report& r = report_;
    r.title = "silodem " + (result_.study.empty() ? std::string("study") : result_.study) +
              (result_.preset.empty() ? "" : " (" + result_.preset + ")");
    r.config = result_.config;
    r.facts.push_back({"folder", fs::absolute(dir_).lexically_normal().string()});
    r.facts.push_back({"study", result_.study});
    r.facts.push_back({"preset", result_.preset});
    r.facts.push_back({"schema version", std::to_string(result_.schemaVersion)});
    const studies::ProvenanceResult& p = result_.provenance;
    r.facts.push_back({"version", p.version});
    r.facts.push_back({"commit", p.commit});
    r.facts.push_back({"build_type", p.buildType});
    r.facts.push_back({"threads", std::to_string(p.threads)});
    r.facts.push_back({"start_time", p.startTime});
    if (!p.endTime.empty()) {
      r.facts.push_back({"end_time", p.endTime});
      r.facts.push_back({"wall_seconds", fmt(p.wallSeconds, 4)});
      r.facts.push_back({"particle_steps_per_second", fmt(p.particleStepsPerSecond, 4)});
    }
    if (result_.packing) {
      r.facts.push_back({"packing n_mobile", std::to_string(result_.packing->nMobile)});
      r.facts.push_back({"packing n_base", std::to_string(result_.packing->nBase)});
      r.tables.push_back(ReportTable{"Headline numbers: initial packing", {"quantity", "value", "unit"},
                                     initialRows(result_.packing->snapshot)});
    }
    if (!result_.summaries.empty()) {
      ReportTable t{"Headline numbers: runs",
                    {"run", "v_s (d/tau)", "initial saturation (mg/d^2)", "min saturation (mg/d^2)",
                     "at wall distance (d)", "saturation at stop (mg/d^2)", "final saturation (mg/d^2)",
                     "final apparent mass", "final kappa", "final l (d)", "height change (%)"},
                    {}};
      for (std::size_t i = 0; i < result_.summaries.size(); ++i) {
        const RunSummary& s = result_.summaries[i];
        std::string label = s.label;
        if (label.empty()) label = i < result_.runs.size() && !result_.runs[i].label.empty() ? result_.runs[i].label
                                                                                           : std::to_string(i + 1);
        t.rows.push_back({label, fmt(s.wallVelocity), fmt(s.initialSaturationStress), fmt(s.minSaturationStress),
                          fmt(s.minSaturationWallDistance), fmt(s.stopSaturationStress),
                          fmt(s.finalSaturationStress), fmt(s.finalApparentMass), fmt(s.finalKappa), fmt(s.finalL),
                          fmt(s.heightChangePercent)});
      }
      r.tables.push_back(t);
    }
    const fs::path html = dir_ / "report.html";
    try {
      writeReport(r, html);
      written_.push_back(html);
    } catch (const std::exception& e) {
      if (opt_.log) opt_.log(std::string("report.html not written: ") + e.what());
    }
  }

  fs::path dir_, figures_;
  const RenderStudyOptions& opt_;
  studies::StudyResult result_;
  std::unique_ptr<OffscreenContext> gl_;
  std::map<std::string, ParticleTable> tables_;
  std::vector<std::pair<double, double>> bands_;
  std::vector<std::string> bandNames_;
  double cylinderRadius_ = kNaN;
  Report report_;
  std::vector<fs::path> written_;
};

}  // namespace

std::vector<fs::path> renderStudy(const fs::path& dir, const RenderStudyOptions& options) {
  const json result = detail::readResultJson(dir / "result.json");
  // The tradeoff study has no snapshots or wall runs of its own kind: its figure is a different one.
  if (detail::text(detail::member(result, "study")) == "tradeoff")
    return detail::renderTradeoffStudy(dir, result, options);
  StudyFigures figures(dir, options);
  return figures.run(result);
}

}  // namespace silodem::render
