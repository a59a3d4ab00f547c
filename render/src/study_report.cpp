// report.html of a study: facts, headline tables and every figure with its caption.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"

namespace silodem::render::detail {

std::vector<std::string> StudyFigures::row(const std::string& name, double value, const char* unit) {
  return {name, fmt(value, 4), unit};
}

std::vector<std::vector<std::string>> StudyFigures::initialRows(const Snapshot& s) {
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

void StudyFigures::writeTheReport() {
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

}  // namespace silodem::render::detail
