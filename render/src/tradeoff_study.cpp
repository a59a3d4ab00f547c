#include "tradeoff_study.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "number_text.h"
#include "report_html.h"
#include "silodem/render/colour.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/pareto_figure.h"
#include "silodem/render/render_error.h"
#include "silodem/studies/results/number_text.h"
#include "tradeoff_result.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace silodem::render::detail {

namespace {

using studies::TradeoffBase;
using studies::TradeoffParetoPoint;
using studies::TradeoffQuantity;
using studies::TradeoffResult;
using studies::TradeoffRun;

const char* kFigure = "tradeoff_pareto.png";

// The sweeps studies/src/tradeoff.cpp runs, in the order of the legend. Their colours stay the
// same from one study to the next, so that figures compare.
struct SweepStyle {
  const char* sweep;
  const char* label;
  Rgb colour;
  Marker marker;
};
const SweepStyle kSweepStyles[] = {
    {"dt", "dt", paletteColour(0), Marker::Circle},
    {"kn", "k_n", paletteColour(1), Marker::Square},
    {"skin", "skin", paletteColour(2), Marker::Diamond},
    {"settle_threshold", "settle threshold", paletteColour(3), Marker::Circle},
    {"size", "size N", paletteColour(4), Marker::Square},
    {"wall_speed", "wall speed v_s", paletteColour(5), Marker::Diamond},
    {"base", "base run", paletteColour(6), Marker::Plus},
    {"replica", "replicas", Rgb{150, 150, 150}, Marker::Cross},
};

bool drawable(const TradeoffRun& r) { return r.ok() && !r.duplicate(); }

// Groups for the sweeps present (duplicates and failures aside), known sweeps first in their
// order, then any other by first appearance.
std::vector<std::string> sweepsPresent(const TradeoffResult& t) {
  std::vector<std::string> out;
  for (const SweepStyle& s : kSweepStyles)
    if (std::any_of(t.runs.begin(), t.runs.end(), [&](const TradeoffRun& r) { return drawable(r) && r.sweep == s.sweep; }))
      out.push_back(s.sweep);
  for (const TradeoffRun& r : t.runs)
    if (drawable(r) && std::find(out.begin(), out.end(), r.sweep) == out.end()) out.push_back(r.sweep);
  return out;
}

// `unknown` counts the sweeps not in kSweepStyles met so far (a newer study's): they take the
// palette in turn, with crosses.
ParetoGroup groupFor(const std::string& sweep, std::size_t& unknown) {
  for (const SweepStyle& s : kSweepStyles)
    if (sweep == s.sweep) return {s.label, s.colour, s.marker};
  return {sweep.empty() ? "(no sweep)" : sweep, paletteColour(unknown++), Marker::Cross};
}

std::vector<ParetoPanel> panelsFor(const TradeoffResult& t, const std::vector<std::string>& sweeps) {
  std::vector<ParetoPanel> panels;
  for (const TradeoffQuantity& q : t.quantities) {
    ParetoPanel p;
    p.title = q.label.empty() ? q.key : q.label;
    if (q.errorIsValue()) p.errorLabel = "value itself (" + (q.unit.empty() ? std::string("1") : q.unit) + ")";
    for (const TradeoffRun& r : t.runs) {
      if (!drawable(r)) continue;
      const auto group = static_cast<std::size_t>(std::find(sweeps.begin(), sweeps.end(), r.sweep) - sweeps.begin());
      p.points.push_back({group, r.wallSeconds, r.error(q.key), r.uncertainty(q.key)});
    }
    auto front = t.pareto.find(q.key);
    if (front != t.pareto.end())
      for (const TradeoffParetoPoint& f : front->second) p.front.push_back({f.wallSeconds, f.error});
    p.noiseFloor = studies::valueAt(t.noiseFloor.nudgedMax, q.key);
    panels.push_back(std::move(p));
  }
  return panels;
}

// "1.5", "0" or "n/a", with " ± 0.3" where an uncertainty is known (studies/ writes 0 for a
// reference against itself and for model quantities: nothing to show there).
std::string percent(double error, double sigma) {
  if (!std::isfinite(error)) return "n/a";
  // Whole digits are kept: 3580 %, not 3.58e+03 %.
  const double pc = 100.0 * error;
  const int digits = pc == 0.0 ? 1 : static_cast<int>(std::floor(std::log10(std::abs(pc)))) + 1;
  std::string s = error == 0.0 ? "0" : fmt(pc, std::max(3, digits));
  if (std::isfinite(sigma) && sigma > 0.0) s += " \u00b1 " + fmt(100.0 * sigma, 2);
  return s;
}

std::string valueText(const TradeoffRun& r) {
  std::string s = fmt(r.value, 4);
  if (!r.unit.empty() && r.unit != "1" && std::isfinite(r.value)) s += " " + r.unit;
  if (r.reference) s += " (ref)";
  return s;
}

ReportTable runsTable(const TradeoffResult& t) {
  ReportTable table{"Runs: cost and error against the sweep's reference (%)",
                    {"sweep", "value", "tag", "status", "wall (s)", "p-steps/s"},
                    {},
                    "Each run's error of every quantity against the most accurate setting of its sweep, in per cent, "
                    "with its one-sigma uncertainty from replicas where known."};
  for (const TradeoffQuantity& q : t.quantities)
    table.header.push_back((q.label.empty() ? q.key : q.label) + (q.errorIsValue() ? " (value, %)" : " (%)"));
  for (const TradeoffRun& r : t.runs) {
    if (r.duplicate()) continue;
    std::vector<std::string> row{r.sweep, valueText(r), r.tag, r.status, fmt(r.wallSeconds),
                                 studies::formatRate(r.particleStepsPerSecond)};
    for (const TradeoffQuantity& q : t.quantities) row.push_back(percent(r.error(q.key), r.uncertainty(q.key)));
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::string caption(const TradeoffResult& t, std::size_t failed, std::size_t duplicates) {
  std::string c =
      "Accuracy against cost, one panel per measured quantity. x: wall time of the run (wall movement, relaxation "
      "and any re-settling; log scale, the same in every panel). y: the error of the quantity against the most "
      "accurate setting of the run's sweep, |x - x_ref| / |x_ref| (log scale)";
  if (std::any_of(t.quantities.begin(), t.quantities.end(), [](const TradeoffQuantity& q) { return q.errorIsValue(); }))
    c += "; where the axis says \"value itself\" (energy drift) the value is its own error";
  c += ". One colour and marker per sweep (one setting varied at a time); solid dark line: the Pareto front, the "
       "runs that no cheaper run beats; dashed grey line: replica noise, the largest error of the replicas whose "
       "packing was nudged by a tiny amount, below which differences are chaos rather than the setting; bars: the "
       "1-sigma uncertainty of the error from replicas, where known. Errors of exactly 0 (each sweep's reference, "
       "and runs identical to it) cannot stand on a log axis: they are drawn on the dotted line marked 0, half a "
       "decade or more below the smallest non-zero value of the panel.";
  if (failed) c += " Not drawn: " + std::to_string(failed) + " failed run" + (failed > 1 ? "s" : "") + " (see the table).";
  if (duplicates)
    c += " " + std::to_string(duplicates) + " run" + (duplicates > 1 ? "s" : "") +
         " with the settings of another run (e.g. the base setting within a sweep) are drawn once.";
  return c;
}

// The provenance and the base setting for people, from the typed result.
void addFacts(Report& report, const fs::path& dir, const TradeoffResult& t) {
  // The page is shared: the folder by its own name, never the machine's absolute path.
  report.facts.push_back({"folder", folderName(dir) + " (this page's folder)"});
  report.facts.push_back({"study", "tradeoff" + (t.preset.empty() ? std::string() : " (preset " + t.preset + ")")});
  report.facts.push_back({"complete", t.complete ? "yes" : "no: the result is partial"});
  const studies::ProvenanceResult& p = t.provenance;
  if (!p.startTime.empty()) report.facts.push_back({"started", whenText(p.startTime)});
  if (!p.endTime.empty()) {
    report.facts.push_back({"finished", whenText(p.endTime)});
    report.facts.push_back({"wall time", studies::formatDuration(p.wallSeconds)});
    report.facts.push_back({"speed", studies::formatRate(p.particleStepsPerSecond) + " particle-steps/s"});
  }
  report.facts.push_back({"threads", std::to_string(t.machine.threads) + " of " +
                                         std::to_string(t.machine.hardwareThreads) + " hardware threads"});
  if (!p.version.empty())
    report.facts.push_back({"silodem", p.version + ", commit " + p.commit + ", " + p.buildType + " build"});
  const TradeoffBase& b = t.base;
  report.facts.push_back({"base setting", std::to_string(b.n) + " grains in R = " + fmt(b.radius) + " d; dt = " +
                                              fmt(b.dt) + " tau, k_n = " + fmt(b.kn) + ", gamma_n = " + fmt(b.gammaN) +
                                              ", skin = " + fmt(b.skin) + " d"});
  report.facts.push_back({"base wall program", "v_s = " + fmt(b.wallSpeed) + " d/tau over " + fmt(b.moveDistance) +
                                                   " d, then relaxed until the kinetic energy per grain is below " +
                                                   fmt(b.settleThreshold) + " mgd, at most " + fmt(b.relaxMaxTime) +
                                                   " tau"});
  report.facts.push_back({"replicas", std::to_string(b.replicas) + " (seed " + std::to_string(b.seed) + " on)"});
  report.facts.push_back({"result schema", "version " + std::to_string(t.schemaVersion) + " (SCHEMA.md)"});
}

}  // namespace

std::vector<fs::path> renderTradeoffStudy(const fs::path& dir, const json& result, const RenderStudyOptions& options) {
  const TradeoffResult t = readTradeoffResult(result, dir / "result.json");
  Report report;
  report.title = "silodem tradeoff: accuracy against cost";
  report.config = toJson(t.base);
  auto note = [&](const std::string& what) {
    report.notes.push_back(what);
    if (options.log) options.log(what);
  };
  std::vector<fs::path> written;

  std::size_t failed = 0, duplicates = 0;
  for (const TradeoffRun& r : t.runs) {
    if (r.duplicate()) {
      ++duplicates;
    } else if (!r.ok()) {
      ++failed;
      note("run " + (r.tag.empty() ? r.sweep : r.tag) + " not drawn: " + r.status);
    }
  }
  const std::vector<std::string> sweeps = sweepsPresent(t);
  std::vector<ParetoGroup> groups;
  std::size_t unknown = 0;
  for (const std::string& s : sweeps) groups.push_back(groupFor(s, unknown));

  const fs::path figures = dir / "figures";
  if (t.runs.empty()) note("the result has no runs");
  if (t.quantities.empty()) {
    note(std::string(kFigure) + " not drawn: the result names no quantities");
  } else {
    try {
      std::error_code ec;
      fs::create_directories(figures, ec);
      if (ec) throw RenderError("cannot create " + figures.string() + ": " + ec.message());
      ParetoFigureOptions o;
      o.title = "Accuracy against cost";
      OffscreenContext context;
      renderParetoFigure(groups, panelsFor(t, sweeps), o, figures / kFigure, &context);
      written.push_back(figures / kFigure);
      report.figures.push_back({std::string("figures/") + kFigure, caption(t, failed, duplicates), "Accuracy against cost"});
    } catch (const std::exception& e) {
      note(std::string(kFigure) + " not drawn: " + e.what());
    }
  }

  if (!options.report) return written;
  addFacts(report, dir, t);
  report.lists.push_back({"Recommendations", t.recommendations});
  if (t.recommendations.empty()) report.lists.back().items.push_back("(the result makes none)");
  report.tables.push_back(runsTable(t));
  const fs::path html = dir / "report.html";
  try {
    writeReport(report, html);
    written.push_back(html);
  } catch (const std::exception& e) {
    if (options.log) options.log(std::string("report.html not written: ") + e.what());
  }
  return written;
}

}  // namespace silodem::render::detail
