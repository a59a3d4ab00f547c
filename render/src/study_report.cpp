// report.html of a study: facts, headline tables and every figure with its caption.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"
#include "silodem/studies/results/number_text.h"

#include <tuple>

namespace silodem::render::detail {


// The headline numbers in sentences, filled from the result.
std::vector<std::string> StudyFigures::summarySentences() const {
  std::vector<std::string> out;
  const std::string unitS = " mg/d^2";
  const std::string replicas = result_.replicas > 1 ? " (means over " + std::to_string(result_.replicas) +
                                                          " packings \u00b1 one standard error)"
                                                    : " (one packing)";
  if (!result_.packings.empty()) {
    const studies::InitialSummary& i = result_.initial;
    int vc = 0;
    for (const std::string& b : i.bestFit) vc += b == "vanel-clement";
    out.push_back("The poured packing" + replicas + " is " + meanText(i.height) + " d high, with a saturation stress of " +
                  meanText(i.saturationStress) + unitS + " and an apparent mass of " + meanText(i.apparentMass) +
                  "; its profile is best described by Vanel-Clement in " + std::to_string(vc) + " of " +
                  std::to_string(i.bestFit.size()) + " packings (kappa = " + meanText(i.vanelClementKappa) + ").");
  }
  for (const studies::SpeedSummary& s : result_.speeds) {
    const bool up = s.wallVelocity > 0;
    std::string t = "Moving the wall " + std::string(up ? "up" : "down") + " at " + fmt(std::fabs(s.wallVelocity)) +
                    " d/tau over " + fmt(std::fabs(s.moveDistance)) + " d ";
    if (up)
      t += "lowered the saturation stress from " + meanText(s[&RunSummary::initialSaturationStress]) + " to " +
           meanText(s[&RunSummary::minSaturationStress]) + unitS + " within " +
           meanText(s[&RunSummary::minSaturationWallDistance]) + " d of travel; after relaxing it is " +
           meanText(s[&RunSummary::finalSaturationStress]) + unitS;
    else
      t += "raised the apparent mass from " + meanText(s[&RunSummary::initialApparentMass]) + " to " +
           meanText(s[&RunSummary::finalApparentMass]) + " after relaxing, with a saturation stress of " +
           meanText(s[&RunSummary::finalSaturationStress]) + unitS;
    const studies::ReplicaStat& kappa = s[&RunSummary::finalKappa];
    t += kappa.count > 0 ? ", and the relaxed profile fits Janssen with kappa = " + meanText(kappa) + "."
                         : "; the Janssen fit of the relaxed profile failed.";
    out.push_back(t);
  }
  return out;
}

std::vector<std::vector<std::string>> StudyFigures::initialRows(const studies::InitialSummary& s) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, stat, unit] :
       std::vector<std::tuple<const char*, const studies::ReplicaStat*, const char*>>{
           {"saturation stress", &s.saturationStress, "mg/d^2"},
           {"height", &s.height, "d"},
           {"apparent mass", &s.apparentMass, "1"},
           {"packing fraction", &s.packingFraction, "1"},
           {"Janssen kappa", &s.janssenKappa, "1"},
           {"Janssen l", &s.janssenL, "d"},
           {"Vanel-Clement kappa", &s.vanelClementKappa, "1"},
           {"Vanel-Clement l", &s.vanelClementL, "d"},
           {"Vanel-Clement a", &s.vanelClementA, "d"}})
    rows.push_back({name, meanText(*stat), unit, std::to_string(stat->count)});
  std::string best;
  for (const std::string& b : s.bestFit) best += (best.empty() ? "" : ", ") + b;
  rows.push_back({"best fit (per replica)", best, "", std::to_string(s.bestFit.size())});
  return rows;
}

void StudyFigures::writeTheReport() {
  Report& r = report_;
  r.title = "silodem " + (result_.study.empty() ? std::string("study") : result_.study) +
            (result_.preset.empty() ? "" : " (" + result_.preset + ")");
  r.config = result_.config;
  // The folder's own name only: a page that is shared must not carry the machine's paths.
  r.facts.push_back({"folder", fs::absolute(dir_).lexically_normal().filename().string()});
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
    r.facts.push_back({"wall time", studies::formatDuration(p.wallSeconds) +
                                        (p.resumes > 0 ? " over " + std::to_string(p.resumes + 1) + " sessions" : "")});
    r.facts.push_back({"speed", fmt(p.particleStepsPerSecond, 3) + " particle-steps/s"});
  }
  r.summary = summarySentences();
  r.facts.push_back({"replicas", std::to_string(result_.replicas) +
                                     (result_.replicas > 1 ? " (values: mean \u00b1 one standard error over them)" : "")});
  if (!result_.packings.empty()) {
    r.facts.push_back({"packing n_mobile", std::to_string(result_.packings.front().nMobile)});
    r.facts.push_back({"packing n_base", std::to_string(result_.packings.front().nBase)});
    r.tables.push_back(ReportTable{"Headline numbers: initial packing",
                                   {"quantity", "value", "unit", "replicas"},
                                   initialRows(result_.initial)});
  }
  if (!result_.speeds.empty()) {
    std::vector<std::string> header{"run", "v_s (d/tau)"};
    for (const studies::HeadlineField& f : studies::headlineFields())
      header.push_back(std::string(f.key) + " (" + f.unit + ")");
    header.push_back("replicas");
    ReportTable t{"Headline numbers: wall speeds", header, {}};
    for (const studies::SpeedSummary& s : result_.speeds) {
      std::vector<std::string> row{s.label, fmt(s.wallVelocity)};
      for (const studies::ReplicaStat& h : s.headlines) row.push_back(meanText(h));
      row.push_back(std::to_string(s.replicas));
      t.rows.push_back(row);
    }
    r.tables.push_back(t);
  }
  if (!result_.paper.rows.empty()) {
    ReportTable t{"Against the paper (" + result_.paper.scale + ")", {"claim", "the paper", "ours", "verdict", "why"}, {}};
    for (const studies::PaperRow& p : result_.paper.rows) t.rows.push_back({p.claim, p.paper, p.ours, p.verdict, p.reason});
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
