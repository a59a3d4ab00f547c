#include "silodem/render/compare_renderer.h"

#include <algorithm>
#include <cmath>

#include "number_text.h"
#include "report_html.h"
#include "silodem/render/colour.h"
#include "silodem/render/line_plot_figure.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/render_error.h"
#include "figure_book.h"
#include "study_figures.h"
#include "text_style.h"

namespace silodem::render {

namespace fs = std::filesystem;

namespace {

using studies::ComparedNumber;
using studies::Comparison;
using studies::RunSummary;
using studies::SnapshotResult;
using studies::StudyResult;
using detail::kKappa;
using detail::kSigmaZZ;
using detail::kStressUnit;
using detail::kTau;
using detail::slug;

class CompareFigures : private detail::FigureBook {
 public:
  CompareFigures(const fs::path& out, const Comparison& c, const std::vector<StudyResult>& results,
                 const std::function<void(const std::string&)>& log)
      : FigureBook(out / "figures", log), out_(out), c_(c), results_(results) {
    // The results by their folders' own names: the arguments may be absolute paths of this machine.
    for (const std::string& n : c.names) names_.push_back(detail::folderName(n));
  }

  std::vector<fs::path> run() {
    std::error_code ec;
    fs::create_directories(out_ / "figures", ec);
    if (ec) throw RenderError("cannot create " + (out_ / "figures").string() + ": " + ec.message());
    sweepFigure(&RunSummary::finalKappa, "compare-sweep-kappa.png", "Janssen " + kKappa + " after relaxation", kKappa + " (1)");
    sweepFigure(&RunSummary::finalSaturationStress, "compare-sweep-saturation.png", "Final saturation stress",
                kSigmaZZ + " saturation (" + kStressUnit + ")");
    for (std::size_t j = 0; j < results_.front().speeds.size(); ++j) bandFigure(j);
    stressFigure();
    page();
    return written_;
  }

 private:
  Rgb colourOf(std::size_t k) const { return paletteColour(k); }

  // A headline number against |v_s|, one curve per result, with error bars.
  void sweepFigure(double RunSummary::*q, const std::string& file, const std::string& title, const std::string& yLabel) {
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < results_.size(); ++k) {
      std::vector<const studies::SpeedSummary*> speeds;
      for (const studies::SpeedSummary& s : results_[k].speeds) speeds.push_back(&s);
      std::sort(speeds.begin(), speeds.end(),
                [](auto* a, auto* b) { return std::abs(a->wallVelocity) < std::abs(b->wallVelocity); });
      Curve c{names_[k], {}, {}, colourOf(k), k == 0 ? LineStyle::Solid : LineStyle::Dashed, Marker::Circle};
      // Each result a little to the side on the log axis, so that its bars do not hide another's.
      const double shift = std::pow(1.04, static_cast<double>(k) - 0.5 * static_cast<double>(results_.size() - 1));
      for (const auto* s : speeds) {
        const studies::ReplicaStat& v = (*s)[q];
        c.x.push_back(std::abs(s->wallVelocity) * shift);
        c.y.push_back(v.mean);
        c.yErr.push_back(v.sem);
      }
      curves.push_back(std::move(c));
    }
    bool any = false;
    for (const Curve& c : curves)
      for (double y : c.y) any = any || std::isfinite(y);
    if (!any) {
      note(file + ": no values");
      return;
    }
    PlotFrame f;
    f.title = title;
    f.xLabel = "|v_s| (d/" + kTau + ")";
    f.yLabel = yLabel;
    f.logX = true;
    figure(file, "Wall-speed sweep",
           title + " against the wall speed (log axis), one curve per result, each shifted by a few per cent along the "
           "speed axis so that the bars stay apart; bars: one standard error over replicas (none for a single replica).",
           [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
  }

  // The apparent mass against the wall distance at one wall speed, every result's band.
  void bandFigure(std::size_t j) {
    const studies::SpeedSummary& s = results_.front().speeds[j];
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < results_.size(); ++k)
      for (std::size_t m = 0; m < results_[k].speeds.size() && m < results_[k].bands.size(); ++m)
        if (results_[k].speeds[m].wallVelocity == s.wallVelocity) {
          const studies::SeriesBand& b = results_[k].bands[m];
          Curve c{names_[k], b.wallDistance, b.apparentMassMean, colourOf(k)};
          c.yErr = b.apparentMassSem;
          c.errorBand = true;
          curves.push_back(std::move(c));
        }
    if (curves.size() < 2) return;
    PlotFrame f;
    f.title = "Apparent mass while the wall moves, " + s.label;
    f.xLabel = "wall displacement (d)";
    f.yLabel = "apparent mass (1)";
    figure("compare-" + slug(s.label) + "-apparent-mass.png", "Series",
           "Apparent mass against the wall displacement at " + s.label +
               ", one curve per result; bands: one standard error over replicas.",
           [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
  }

  // sigma_zz against depth in the matching snapshot of every result: replica 0's initial
  // packing, or its relaxed snapshot after the first wall speed.
  void stressFigure() {
    std::vector<Curve> curves;
    std::string which = "initial packing";
    for (std::size_t k = 0; k < results_.size(); ++k) {
      const StudyResult& r = results_[k];
      const SnapshotResult* s = nullptr;
      const auto runs = r.runsOf(0);
      if (!runs.empty() && !runs.front()->snapshots.empty()) {
        s = &runs.front()->snapshots.back();
        which = "relaxed snapshot after " + runs.front()->label;
      } else if (!r.packings.empty()) {
        s = &r.packings.front().snapshot;
      }
      if (!s) continue;
      Curve c{names_[k], {}, {}, colourOf(k), LineStyle::Solid, Marker::Circle};
      for (std::size_t i = 0; i < s->stress.z.size(); ++i) {
        c.x.push_back(s->height - s->stress.z[i]);
        c.y.push_back(s->stress.sigmaZZ[i]);
      }
      curves.push_back(std::move(c));
    }
    if (curves.size() < 2) return;
    PlotFrame f;
    f.title = "Vertical stress, " + which;
    f.xLabel = "depth z0 - z (d)";
    f.yLabel = kSigmaZZ + " (" + kStressUnit + ")";
    f.xMin = 0.0;
    figure("compare-stress.png", "Stress profiles",
           "Vertical stress against depth in the " + which + " of replica 0, one curve per result.",
           [&](const fs::path& png) { renderLinePlot(curves, f, png, &gl()); });
  }

  // A headline number's key for people: the words of headlineFields, else the key's own words.
  static std::string words(const std::string& key) {
    for (const studies::HeadlineField& f : studies::headlineFields())
      if (key == f.key) return f.words;
    std::string w = key;
    std::replace(w.begin(), w.end(), '_', ' ');
    return w;
  }

  void page() {
    detail::Report& r = report_;
    r.title = "silodem compare: " + c_.study;
    r.subtitle = std::to_string(c_.names.size()) + " results; differences from the first, in standard errors";
    std::error_code ec;
    if (fs::exists(out_.parent_path() / "index.html", ec)) r.up = {"../index.html", "\u2191 all runs in this output folder", ""};
    if (fs::exists(out_ / "compare.json", ec)) r.files.push_back({"compare.json", "compare.json", "the comparison's numbers"});
    for (std::size_t k = 0; k < c_.names.size(); ++k)
      r.facts.push_back({"result " + std::to_string(k + 1), names_[k] + " (" + std::to_string(results_[k].replicas) +
                                                                (results_[k].replicas == 1 ? " replica)" : " replicas)")});
    detail::ReportTable cfg{"Config differences", {"field"}, {}, "The config fields whose values differ between the results."};
    for (const std::string& n : names_) cfg.header.push_back(n);
    for (const studies::ConfigDifference& d : c_.config) {
      std::vector<std::string> row{d.key};
      for (const nlohmann::json& v : d.values) row.push_back(v.is_null() ? "(absent)" : v.dump());
      cfg.rows.push_back(row);
    }
    if (!cfg.rows.empty()) r.tables.push_back(cfg);
    detail::ReportTable t{"Headline numbers",
                          {"group", "number", "unit"},
                          {},
                          "Values: mean \u00b1 one standard error over the replicas. Differences from " + names_[0] +
                              ", with z = difference / combined standard error in brackets; * marks |z| > 2."};
    for (std::size_t k = 0; k < c_.names.size(); ++k) {
      t.header.push_back(names_[k]);
      if (k > 0) t.header.push_back("difference (z)");
    }
    for (const ComparedNumber& n : c_.numbers) {
      std::vector<std::string> row{n.group, words(n.key), n.unit};
      for (std::size_t k = 0; k < n.stats.size(); ++k) {
        row.push_back(detail::meanText(n.stats[k].mean, n.stats[k].sem));
        if (k == 0) continue;
        std::string d = detail::fmt(n.difference[k], 3);
        if (std::isfinite(n.z[k])) d += " (" + detail::fmt(n.z[k], 2) + (std::fabs(n.z[k]) > 2 ? ")*" : ")");
        else d += " (no uncertainty)";
        row.push_back(d);
      }
      t.rows.push_back(row);
    }
    r.tables.push_back(t);
    for (const std::string& u : c_.unmatched) note("wall speed " + u + " of the first result is missing in another");
    const fs::path html = out_ / "compare.html";
    try {
      detail::writeReport(r, html);
      written_.push_back(html);
    } catch (const std::exception& e) {
      note(std::string("compare.html not written: ") + e.what());
    }
  }

  fs::path out_;
  const Comparison& c_;
  const std::vector<StudyResult>& results_;
  std::vector<std::string> names_;
};

}  // namespace

std::vector<fs::path> renderComparison(const fs::path& outDir, const Comparison& comparison,
                                       const std::vector<StudyResult>& results,
                                       const std::function<void(const std::string&)>& log) {
  if (results.size() < 2) throw RenderError("compare: fewer than two results");
  CompareFigures f(outDir, comparison, results, log);
  return f.run();
}

}  // namespace silodem::render
