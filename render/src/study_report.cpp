// report.html of a study: the summary in sentences, provenance for people, the headline
// numbers with their errors, the stress fits, the paper's table, every figure with its caption
// and the data files, all from the typed result.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <tuple>

#include "number_text.h"
#include "silodem/studies/results/number_text.h"

namespace silodem::render::detail {

namespace {

const std::string kUnitS = " mg/d^2";

// The paper table's text comes from studies in ASCII (" +- "), as result.json keeps it; the page shows "±".
std::string onPage(std::string s) {
  for (std::size_t at = s.find(" +- "); at != std::string::npos; at = s.find(" +- ", at))
    s.replace(at, 4, " \u00b1 ");
  return s;
}

// "l = 21.0 ± 0.9 d, kappa = 0.24 ± 0.01 (32 slabs, rms 1.40 mg/d^2)", after "Janssen: " where
// `name` is given.
std::string fitLine(const FitResult& f, const std::string& name = "") {
  const std::string head = name.empty() ? "" : name + ": ";
  if (!f.ok) return head + "failed" + (f.reason.empty() ? "" : " (" + onPage(f.reason) + ")");
  std::string t = head + "l = " + meanText(f.l, f.lErr) + " d";
  if (std::isfinite(f.a)) t += ", a = " + meanText(f.a, f.aErr) + " d";
  char rms[32];
  std::snprintf(rms, sizeof rms, std::fabs(f.rmsResidual) < 10 ? "%.2f" : "%.0f", f.rmsResidual);
  t += ", kappa = " + meanText(f.kappa, f.kappaErr) + " (" + std::to_string(f.points) + " slabs, rms " + rms + kUnitS +
       ")";
  return t;
}

std::string bestFitName(const std::string& model) {
  if (model == "janssen") return "Janssen";
  if (model == "vanel-clement") return "Vanel-Clement";
  if (model == "janssen-reversed") return "reversed Janssen";
  return "none";
}

}  // namespace

// The headline numbers in sentences, filled from the result.
std::vector<std::string> StudyFigures::summarySentences() const {
  std::vector<std::string> out;
  const std::string replicas = result_.replicas > 1 ? " (means over " + std::to_string(result_.replicas) +
                                                          " packings \u00b1 one standard error)"
                                                    : " (one packing)";
  if (!result_.packings.empty()) {
    const studies::InitialSummary& i = result_.initial;
    // The law that describes most packings best, with its kappa where the summary has one.
    std::map<std::string, int> votes;
    for (const std::string& b : i.bestFit) ++votes[b];
    std::string model;
    int most = 0;
    for (const auto& [m, n] : votes)
      if (n > most) model = m, most = n;
    std::string fit = "no stress law fits its profile";
    if (!model.empty() && bestFitName(model) != "none") {
      fit = "its profile is best described by " + bestFitName(model) + " in " + std::to_string(most) + " of " +
            std::to_string(i.bestFit.size()) + (i.bestFit.size() == 1 ? " packing" : " packings");
      if (model == "janssen") fit += " (kappa = " + meanText(i.janssenKappa) + ")";
      if (model == "vanel-clement") fit += " (kappa = " + meanText(i.vanelClementKappa) + ")";
    }
    out.push_back("The poured packing" + replicas + " is " + meanText(i.height) + " d high, with a saturation stress of " +
                  meanText(i.saturationStress) + kUnitS + " and an apparent mass of " + meanText(i.apparentMass) + "; " +
                  fit + ".");
  }
  for (const studies::SpeedSummary& s : result_.speeds) {
    const bool up = s.wallVelocity > 0;
    std::string t = "Moving the wall " + std::string(up ? "up" : "down") + " at " + fmt(std::fabs(s.wallVelocity)) +
                    " d/tau over " + fmt(std::fabs(s.moveDistance)) + " d ";
    if (up)
      t += "lowered the saturation stress from " + meanText(s[&RunSummary::initialSaturationStress]) + " to " +
           meanText(s[&RunSummary::minSaturationStress]) + kUnitS + " within " +
           meanText(s[&RunSummary::minSaturationWallDistance]) + " d of travel; after relaxing it is " +
           meanText(s[&RunSummary::finalSaturationStress]) + kUnitS;
    else
      t += "raised the apparent mass from " + meanText(s[&RunSummary::initialApparentMass]) + " to " +
           meanText(s[&RunSummary::finalApparentMass]) + " after relaxing, with a saturation stress of " +
           meanText(s[&RunSummary::finalSaturationStress]) + kUnitS;
    const studies::ReplicaStat& kappa = s[&RunSummary::finalKappa];
    t += kappa.count > 0 ? ", and the relaxed profile fits Janssen with kappa = " + meanText(kappa) + "."
                         : "; the Janssen fit of the relaxed profile failed.";
    out.push_back(t);
  }
  if (!result_.paper.rows.empty()) {
    int agrees = 0, differs = 0;
    for (const studies::PaperRow& p : result_.paper.rows) {
      agrees += p.verdict == "agrees";
      differs += p.verdict == "differs";
    }
    const std::size_t others = result_.paper.rows.size() - agrees - differs;
    out.push_back("Against the paper: of " + std::to_string(result_.paper.rows.size()) + " claims, " +
                  std::to_string(agrees) + " agree and " + std::to_string(differs) + " differ" +
                  (others ? "; " + std::to_string(others) + " are not comparable here" : std::string()) +
                  " (the table below gives the reason of each verdict).");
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
  for (const std::string& b : s.bestFit) best += (best.empty() ? "" : ", ") + bestFitName(b);
  rows.push_back({"best fit (per replica)", best, "", std::to_string(s.bestFit.size())});
  return rows;
}

void StudyFigures::writeTheReport() {
  Report& r = report_;
  const studies::ProvenanceResult& p = result_.provenance;
  r.title = "silodem " + (result_.study.empty() ? std::string("study") : result_.study) +
            (result_.preset.empty() ? "" : " (" + result_.preset + ")") +
            (p.engine != "silodem" ? ", run by " + p.engine : "");
  if (!result_.paper.scale.empty()) r.subtitle = result_.paper.scale;
  if (!p.startTime.empty()) r.subtitle += (r.subtitle.empty() ? "" : "; ") + std::string("run ") + whenText(p.startTime);
  r.config = result_.config;
  // The page is shared: the folder by its own name, never the machine's absolute path.
  r.facts.push_back({"folder", folderName(dir_) + " (this page's folder)"});
  r.facts.push_back({"study", result_.study});
  r.facts.push_back({"preset", result_.preset});
  r.facts.push_back({"replicas", std::to_string(result_.replicas) +
                                     (result_.replicas > 1 ? " independent pours; values are the mean \u00b1 one "
                                                             "standard error over them"
                                                           : " (one packing: no error over packings)")});
  if (!result_.packings.empty())
    r.facts.push_back({"grains", std::to_string(result_.packings.front().nMobile) + " mobile and " +
                                     std::to_string(result_.packings.front().nBase) + " fixed in the base"});
  r.facts.push_back({"started", whenText(p.startTime)});
  if (!p.endTime.empty()) {
    r.facts.push_back({"finished", whenText(p.endTime)});
    r.facts.push_back({"wall time", studies::formatDuration(p.wallSeconds) +
                                        (p.resumes > 0 ? " over " + std::to_string(p.resumes + 1) + " sessions" : "")});
    r.facts.push_back({"speed", studies::formatRate(p.particleStepsPerSecond) + " particle-steps/s (" +
                                    studies::formatRate(static_cast<double>(p.particleSteps)) + " particle-steps in all)"});
  } else {
    r.facts.push_back({"finished", "not yet: the result is partial"});
  }
  if (p.engine != "silodem") {
    // An imported run: its steps are the other engine's, its measurements silodem's.
    r.facts.push_back({"engine", p.engineVersion + " on " + std::to_string(p.ranks) + " MPI rank" +
                                     (p.ranks == 1 ? "" : "s") + "; the wall time and speed are its own"});
    r.facts.push_back({"imported from", folderName(p.source) + " (the export folder)"});
    r.facts.push_back(
        {"packings poured by", p.pouredBy == "lammps" ? "LAMMPS (fix pour, onto silodem's base)" : "silodem"});
    r.facts.push_back({"measured by", "silodem " + p.version + ", commit " + p.commit + ", " + p.buildType + " build"});
  } else {
    r.facts.push_back({"threads", std::to_string(p.threads)});
    r.facts.push_back({"silodem", p.version + ", commit " + p.commit + ", " + p.buildType + " build"});
  }
  r.facts.push_back({"result schema", "version " + std::to_string(result_.schemaVersion) + " (SCHEMA.md)"});
  r.summary = summarySentences();

  const std::string errors = result_.replicas > 1
                                 ? "Values: mean \u00b1 one standard error over the replicas, the digits set by the error."
                                 : "One packing: values without an error over packings.";
  if (!result_.packings.empty())
    r.tables.push_back(ReportTable{"Headline numbers: the poured packing",
                                   {"quantity", "value", "unit", "replicas"},
                                   initialRows(result_.initial), errors});
  if (!result_.speeds.empty()) {
    // One column a wall speed, one row a number: the speeds read side by side.
    std::vector<std::string> header{"quantity", "unit"};
    for (const studies::SpeedSummary& s : result_.speeds) header.push_back("v_s = " + signedFmt(s.wallVelocity) + " d/tau");
    ReportTable t{"Headline numbers: each wall speed", header, {}, errors};
    std::vector<std::string> travel{"wall travel", "d"}, replicas{"replicas", ""};
    for (const studies::SpeedSummary& s : result_.speeds) {
      travel.push_back(signedFmt(s.moveDistance));
      replicas.push_back(std::to_string(s.replicas));
    }
    t.rows.push_back(travel);
    const auto& fields = studies::headlineFields();
    for (std::size_t k = 0; k < fields.size(); ++k) {
      std::vector<std::string> row{fields[k].words, fields[k].unit};
      for (const studies::SpeedSummary& s : result_.speeds) row.push_back(meanText(s.headlines[k]));
      t.rows.push_back(row);
    }
    t.rows.push_back(replicas);
    r.tables.push_back(t);
  }
  // The fits of the stress profiles behind the figures (replica 0), each with the errors of its
  // own least-squares fit.
  {
    ReportTable t{"Stress-profile fits (replica 0)", {"snapshot", "Janssen", "Vanel-Clement", "best fit"}, {},
                  "Errors: one standard error from the fit's own covariance; slabs: the virial slabs fitted; rms: the "
                  "root-mean-square residual. The best fit has the least residual per degree of freedom. A reversed "
                  "Janssen fit is listed in the best-fit column where it is best."};
    auto add = [&](const std::string& where, const Snapshot& s) {
      std::string best = bestFitName(s.bestFit);
      if (s.bestFit == "janssen-reversed") best += " (" + fitLine(s.janssenReversed, "reversed Janssen") + ")";
      t.rows.push_back({where, fitLine(s.janssen), fitLine(s.vanelClement), best});
    };
    if (!result_.packings.empty()) add("poured packing", result_.packings.front().snapshot);
    for (const WallRunResult* run : result_.runsOf(0))
      for (const Snapshot& s : run->snapshots)
        if (!s.stress.z.empty()) add(run->label + ", " + s.label, s);
    if (!t.rows.empty()) r.tables.push_back(t);
  }
  if (!result_.paper.rows.empty()) {
    ReportTable t{"Against the paper", {"claim", "the paper", "ours", "verdict", "why"}, {},
                  "Scale: " + result_.paper.scale + ". Verdicts use Student's t over the replicas (SCHEMA.md)."};
    for (const studies::PaperRow& row : result_.paper.rows)
      t.rows.push_back({row.claim, onPage(row.paper), onPage(row.ours), row.verdict, onPage(row.reason)});
    r.tables.push_back(t);
  }
  // The overview over wall speeds first, then the packing, then each run.
  std::stable_partition(r.figures.begin(), r.figures.end(),
                        [](const ReportFigure& f) { return f.section == kSweepSection; });

  r.files.push_back({"result.json", "result.json", "every number of this page and more (SCHEMA.md)"});
  for (const std::string& pvd : paraviewCollections_)
    r.files.push_back({pvd, pvd, "a run for ParaView: grains, contacts and the container of every snapshot in time "
                                 "order (README: ParaView)"});
  std::error_code ec;
  if (fs::is_directory(dir_ / "snapshots", ec)) {
    std::vector<std::string> csvs;
    std::size_t contacts = 0, vtps = 0;
    for (const auto& e : fs::directory_iterator(dir_ / "snapshots", ec)) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() == ".vtp" || e.path().extension() == ".vti") ++vtps;
      else if (name.size() > 13 && name.compare(name.size() - 13, 13, "_contacts.csv") == 0) ++contacts;
      else if (e.path().extension() == ".csv") csvs.push_back(name);
    }
    std::sort(csvs.begin(), csvs.end());
    for (const std::string& c : csvs)
      r.files.push_back({"snapshots/" + c, "snapshots/" + c,
                         "the grains of a snapshot (id, position, radius, velocities, stress tensor)"});
    if (contacts > 0 || vtps > 0)
      r.files.push_back({"", "", "beside them in snapshots/: " + std::to_string(contacts) +
                                     " contact networks (<snapshot>_contacts.csv) and " + std::to_string(vtps) +
                                     " VTK files (.vtp: grains, contacts, container; .vti: coarse-grained fields)"});
  }
  if (fs::exists(dir_.parent_path() / "index.html", ec) || opt_.linkIndex)
    r.up = {"../index.html", "\u2191 all runs in this output folder", ""};

  const fs::path html = dir_ / "report.html";
  try {
    writeReport(r, html);
    written_.push_back(html);
  } catch (const std::exception& e) {
    if (opt_.log) opt_.log(std::string("report.html not written: ") + e.what());
  }
}

}  // namespace silodem::render::detail
