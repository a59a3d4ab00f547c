#include "silodem/studies/results/paper_comparison.h"

#include <algorithm>
#include <cmath>

#include "silodem/studies/results/number_text.h"

namespace silodem::studies {

namespace {

constexpr double kPaperRadius = 10;  // d

std::string withError(double mean, double sem, const std::string& unit) {
  const std::string t = formatWithError(mean, sem, " +- ", 3);
  return unit.empty() ? t : t + " " + unit;
}

std::string withError(const ReplicaStat& s, const std::string& unit) { return withError(s.mean, s.sem, unit); }

// The per-replica difference a - b of two statistics over the same replicas (paired: each
// replica's two values come from one packing, so its own scatter cancels).
ReplicaStat paired(const ReplicaStat& a, const ReplicaStat& b) {
  std::vector<double> d;
  for (size_t k = 0; k < a.values.size() && k < b.values.size(); ++k) d.push_back(a.values[k] - b.values[k]);
  return replicaStat(d);
}

// "agrees" when the sign the paper expects holds at 95 % (Student's t with count - 1 degrees of
// freedom: with two replicas a difference must be 12.7 standard errors from zero), "differs"
// when the opposite sign does, else not comparable: the replicas cannot tell.
void verdictBySign(PaperRow& row, const ReplicaStat& d, bool expectPositive, const std::string& what) {
  if (!std::isfinite(d.sem) || d.count < 2) {
    row.verdict = "not comparable";
    row.reason = "one replica: no standard error to judge " + what + " by";
    return;
  }
  const double t = studentT95(d.count - 1);
  const double z = d.mean / d.sem * (expectPositive ? 1 : -1);
  const std::string by = formatNumber(std::fabs(d.mean / d.sem), 3) + " standard errors from zero (95 % needs " +
                         formatNumber(t, 3) + " with " + std::to_string(d.count) + " replicas)";
  if (z > t) {
    row.verdict = "agrees";
    row.reason = what + " has the paper's sign, " + by;
  } else if (z < -t) {
    row.verdict = "differs";
    row.reason = what + " has the opposite sign, " + by;
  } else {
    row.verdict = "not comparable";
    row.reason = what + " is " + by + ": more replicas are needed to tell";
  }
}

// The standard error of the mean difference of two speeds' Janssen kappa from the fits' own
// errors: sqrt(<e_a^2> + <e_b^2>) / sqrt(K) over the replicas whose relaxed fits are ok.
double pairedFitError(const StudyResult& r, double va, double vb) {
  double sum = 0;
  int k = 0;
  for (int rep = 0; rep < r.replicas; ++rep) {
    double ea = NAN, eb = NAN;
    for (const WallRunResult* run : r.runsOf(rep)) {
      if (run->snapshots.empty() || !run->snapshots.back().janssen.ok) continue;
      if (run->wallVelocity == va) ea = run->snapshots.back().janssen.kappaErr;
      if (run->wallVelocity == vb) eb = run->snapshots.back().janssen.kappaErr;
    }
    if (std::isfinite(ea) && std::isfinite(eb)) {
      sum += ea * ea + eb * eb;
      ++k;
    }
  }
  return k ? std::sqrt(sum / k / k) : kNoValue;
}

// How far ours may lie from a number the paper gives as "about": the 95 % interval (none from
// one packing) plus 10 % of the paper's value.
double aboutSlack(const ReplicaStat& ours, double paper) {
  return (std::isfinite(ours.sem) ? studentT95(ours.count - 1) * ours.sem : 0) + 0.1 * paper;
}

const SpeedSummary* fastest(const std::vector<const SpeedSummary*>& s) {
  return s.empty() ? nullptr : *std::max_element(s.begin(), s.end(), [](auto* a, auto* b) {
    return std::fabs(a->wallVelocity) < std::fabs(b->wallVelocity);
  });
}
const SpeedSummary* slowest(const std::vector<const SpeedSummary*>& s) {
  return s.empty() ? nullptr : *std::min_element(s.begin(), s.end(), [](auto* a, auto* b) {
    return std::fabs(a->wallVelocity) < std::fabs(b->wallVelocity);
  });
}

}  // namespace

PaperComparison compareWithPaper(const StudyResult& r, int n, double radius) {
  PaperComparison c;
  c.scale = "N = " + formatNumber(n) + ", R = " + formatNumber(radius) + " d, " + std::to_string(r.replicas) +
            (r.replicas == 1 ? " packing" : " replicas") + " (the paper: N = 50000, R = 10 d, one packing)";
  const bool paperWidth = radius == kPaperRadius;

  if (!r.packings.empty()) {
    PaperRow row{"form of the initial stress profile", "Vanel-Clement (hydrostatic near the top, Janssen below)", "",
                 "", ""};
    int vc = 0;
    for (const std::string& b : r.initial.bestFit) vc += b == "vanel-clement";
    const int k = static_cast<int>(r.initial.bestFit.size());
    row.ours = "best fit Vanel-Clement in " + std::to_string(vc) + " of " + std::to_string(k) + " packings";
    row.verdict = 2 * vc > k ? "agrees" : "differs";
    row.reason = "the best fit by residual per degree of freedom (SCHEMA.md, best_fit)";
    c.rows.push_back(row);
  }

  std::vector<const SpeedSummary*> up, down;
  for (const SpeedSummary& s : r.speeds) (s.wallVelocity > 0 ? up : down).push_back(&s);

  for (const SpeedSummary* s : up) {
    PaperRow row{"wall distance of the saturation-stress minimum, " + s->label, "about 0.3 d, at all speeds", "", "",
                 ""};
    const ReplicaStat& at = (*s)[&RunSummary::minSaturationWallDistance];
    row.ours = withError(at, "d");
    // The series resolves the distance to one sample: |v_s| times the series interval.
    const double sample = std::fabs(s->wallVelocity) * r.config.value("measure", nlohmann::json::object()).value("series_interval", 1.0);
    const double slack = (std::isfinite(at.sem) ? studentT95(at.count - 1) * at.sem : 0) + sample;
    // The wall distance is a sum of steps times dt: one sample away may be 1e-14 more.
    row.verdict = std::fabs(at.mean - 0.3) <= slack * (1 + 1e-9) ? "agrees" : "differs";
    row.reason = "|ours - 0.3 d| = " + formatNumber(std::fabs(at.mean - 0.3), 2) + " d against the 95 % interval plus one series sample (" +
                 formatNumber(slack, 2) + " d)";
    c.rows.push_back(row);
  }
  for (const SpeedSummary* s : up) {
    PaperRow row{"pile height after relaxation, " + s->label, "3.7 % higher for v_s >= 1e-3 d/tau moved 1e3 tau (1 d and more)",
                 "", "", ""};
    const ReplicaStat& h = (*s)[&RunSummary::heightChangePercent];
    row.ours = withError(h, "%") + " after " + formatNumber(s->moveDistance, 3) + " d";
    if (std::fabs(s->moveDistance) < 1) {
      row.verdict = "not comparable";
      row.reason = "the wall moved less than the paper's 1 d";
    } else {
      const double slack = aboutSlack(h, 3.7);
      row.verdict = std::fabs(h.mean - 3.7) <= slack ? "agrees" : "differs";
      row.reason = "|ours - 3.7 %| = " + formatNumber(std::fabs(h.mean - 3.7), 2) + " % against " +
                   (std::isfinite(h.sem) ? "the 95 % interval plus " : "(one packing: no interval) ") +
                   "the paper's 'about' (10 %): " + formatNumber(slack, 2) + " %";
    }
    c.rows.push_back(row);
  }
  if (up.size() >= 2) {
    const SpeedSummary *f = fastest(up), *sl = slowest(up);
    const std::string pair = f->label + " against " + sl->label;
    PaperRow sat{"final saturation stress, " + pair, "the faster the wall, the larger", "", "", ""};
    const ReplicaStat d = paired((*f)[&RunSummary::finalSaturationStress], (*sl)[&RunSummary::finalSaturationStress]);
    sat.ours = "difference " + withError(d, "mg/d^2") + " (per packing)";
    verdictBySign(sat, d, true, "the difference");
    c.rows.push_back(sat);
    PaperRow kappa{"kappa after relaxation, " + pair, "kappa falls as v_s grows (0.44 at 0.1 d/tau over 100 d)", "", "",
                   ""};
    ReplicaStat dk = paired((*f)[&RunSummary::finalKappa], (*sl)[&RunSummary::finalKappa]);
    // Each fit has an error of its own (kappa_err of the relaxed snapshot). Where the replicas
    // agree more closely than those errors allow, the spread understates the uncertainty:
    // the difference is then judged by the fits' errors, which rest on many profile points.
    const double fitError = pairedFitError(r, f->wallVelocity, sl->wallVelocity);
    const bool byFits = std::isfinite(fitError) && !(dk.sem >= fitError);
    kappa.ours = "difference " + withError(dk.mean, byFits ? fitError : dk.sem, "") + " (per packing" +
                 (byFits ? "; the fits' own error" : "") + "); " + f->label + ": " +
                 withError((*f)[&RunSummary::finalKappa], "");
    if (byFits) {
      const double z = -dk.mean / fitError;
      kappa.verdict = z > 1.96 ? "agrees" : z < -1.96 ? "differs" : "not comparable";
      kappa.reason = "the replicas agree more closely than the fits' own errors, so the difference is judged by those: " +
                     formatNumber(std::fabs(dk.mean / fitError), 3) + " of them from zero (95 %: 1.96)";
    } else {
      verdictBySign(kappa, dk, false, "the difference");
    }
    c.rows.push_back(kappa);
  }
  for (const SpeedSummary* s : up) {
    PaperRow row{"minimum saturation stress, " + s->label, "about 11 mg/d^2 at R = 10 d", "", "", ""};
    row.ours = withError((*s)[&RunSummary::minSaturationStress], "mg/d^2");
    row.verdict = paperWidth ? "" : "not comparable";
    if (paperWidth) {
      const ReplicaStat& m = (*s)[&RunSummary::minSaturationStress];
      const bool near = std::fabs(m.mean - 11) <= aboutSlack(m, 11);
      row.verdict = near ? "agrees" : "differs";
      row.reason = "within, or not, the 95 % interval plus the paper's 'about' (10 %) of 11 mg/d^2";
    } else {
      row.reason = "the saturation stress scales with R (rho g l, l proportional to R): R = " + formatNumber(radius) +
                   " d, not 10 d";
    }
    c.rows.push_back(row);
  }
  for (const SpeedSummary* s : down) {
    PaperRow row{"stress at the base after moving down and relaxing, " + s->label, "grows, and stays after relaxation",
                 "", "", ""};
    const ReplicaStat d = paired((*s)[&RunSummary::finalApparentMass], (*s)[&RunSummary::initialApparentMass]);
    row.ours = "apparent mass change " + withError(d, "") + " (per packing)";
    verdictBySign(row, d, true, "the change");
    c.rows.push_back(row);
  }
  return c;
}

}  // namespace silodem::studies
