#include "silodem/studies/results/number_text.h"
#include "silodem/studies/tradeoff_recommendations.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "silodem/studies/results/tradeoff_quantities.h"
#include "silodem/studies/tradeoff_sweeps.h"

namespace silodem::studies {

namespace {


std::string percent(double fraction) { return formatNumber(100 * fraction, 3) + " %"; }

// Whether a run meets a tolerance, given its error e and one-sigma uncertainty u: "within" when
// even e + 2u is inside it, "beyond" when even e - 2u is outside, else the replicas cannot tell.
enum class Verdict { Within, Beyond, Undecided, NoValue };

// What one sweep allows for one quantity and tolerance.
class SweepAdvice {
 public:
  SweepAdvice(const TradeoffSweepDef& sweep, const std::vector<const TradeoffRun*>& runs, const std::string& key,
              double tolerance)
      : sd_(sweep), rs_(runs), key_(key), tol_(tolerance) {
    // From the most accurate value outwards.
    std::sort(rs_.begin(), rs_.end(), [&](const TradeoffRun* a, const TradeoffRun* b) {
      return sd_.accurateIsSmall ? a->value < b->value : a->value > b->value;
    });
    unit_ = rs_.front()->unit;
  }

  std::string text() const {
    const TradeoffRun* ref = nullptr;
    for (const TradeoffRun* r : rs_)
      if (r->reference) ref = r;
    std::string p = sd_.phrase;
    if (!ref || verdict(ref) == Verdict::NoValue) return p + ": no value at the reference";
    // Walk outwards while every run so far is surely within the tolerance.
    const TradeoffRun* last = nullptr;
    const TradeoffRun* next = nullptr;
    for (const TradeoffRun* r : rs_) {
      if (verdict(r) != Verdict::Within) {
        next = r;
        break;
      }
      last = r;
    }
    if (!last) p += ": not even the reference is resolved";
    else if (!next) p += ": any of the grid (" + valueText(rs_.front()) + " .. " + valueText(rs_.back()) + ")";
    else if (last == rs_.front()) p += ": only the reference " + valueText(last);
    else p += std::string(sd_.accurateIsSmall ? " at most " : " at least ") + valueText(last);
    if (!next) return p;
    const Verdict v = verdict(next);
    p += " (" + describe(next) + (v == Verdict::Undecided ? ": undecided at this precision" : "");
    // Where the setting surely breaks the tolerance, if the grid goes that far.
    if (v != Verdict::Beyond) {
      auto it = std::find(rs_.begin(), rs_.end(), next);
      for (++it; it != rs_.end(); ++it)
        if (verdict(*it) == Verdict::Beyond) {
          p += "; surely not " + valueText(*it) + ": off by " + percent(error(*it)) + " +- " +
               percent(2 * uncertainty(*it));
          break;
        }
    }
    return p + ")";
  }

 private:
  double error(const TradeoffRun* r) const { return r->ok() ? r->error(key_) : kNoValue; }
  double uncertainty(const TradeoffRun* r) const { return r->ok() ? r->uncertainty(key_) : kNoValue; }

  std::string valueText(const TradeoffRun* r) const {
    std::string t = formatNumber(r->value, 3);
    if (unit_ != "1" && !unit_.empty()) t += " " + unit_;
    return t;
  }

  Verdict verdict(const TradeoffRun* r) const {
    const double e = error(r), u = std::isfinite(uncertainty(r)) ? uncertainty(r) : 0.0;
    if (!std::isfinite(e)) return Verdict::NoValue;
    if (e + 2 * u <= tol_) return Verdict::Within;
    if (e - 2 * u > tol_) return Verdict::Beyond;
    return Verdict::Undecided;
  }

  std::string describe(const TradeoffRun* r) const {
    const double e = error(r), u = uncertainty(r);
    std::string t = std::string(sd_.phrase) + " = " + valueText(r) + " is ";
    if (!std::isfinite(e)) return t + (r->ok() ? std::string("without a value") : r->status);
    t += "off by " + percent(e);
    if (std::isfinite(u) && u > 0) t += " +- " + percent(2 * u);
    return t;
  }

  const TradeoffSweepDef& sd_;
  std::vector<const TradeoffRun*> rs_;
  std::string key_;
  double tol_;
  std::string unit_;
};

}  // namespace

std::vector<std::string> tradeoffRecommendations(const TradeoffResult& result, const std::vector<double>& tolerances) {
  std::vector<std::string> lines;
  for (double tol : tolerances) {
    for (const TradeoffQuantityDef& q : tradeoffQuantities()) {
      std::ostringstream line;
      line << "for " << q.label << (q.raw ? " below " : " within ") << formatNumber(100 * tol, 3) << " %: ";
      std::vector<std::string> parts;
      for (const TradeoffSweepDef& sd : tradeoffSweeps()) {
        std::vector<const TradeoffRun*> rs;
        for (const TradeoffRun& r : result.runs)
          if (r.sweep == sd.name) rs.push_back(&r);
        if (rs.size() >= 2) parts.push_back(SweepAdvice(sd, rs, q.key, tol).text());
      }
      for (size_t k = 0; k < parts.size(); ++k) line << (k ? ", " : "") << parts[k];
      // How many replicas would decide the tolerance: two means of M runs differ by
      // sigma_1 sqrt(2/M) (sigma_1 the relative scatter of one run, the rms difference of two
      // runs over sqrt 2), and "within" needs twice that below the tolerance.
      const double rms = valueAt(result.noiseFloor.nudgedRms, q.key);
      if (!q.model && std::isfinite(rms) && rms > 0) {
        const double sigma1 = rms / std::sqrt(2.0);
        const double needed = std::ceil(8 * sigma1 * sigma1 / (tol * tol));
        line << "; one run scatters by " << percent(sigma1) << ", so deciding " << formatNumber(100 * tol, 3)
             << " % takes about " << static_cast<long long>(needed) << (needed == 1 ? " run" : " runs")
             << " a setting (this grid: " << result.base.replicas << ")";
      }
      lines.push_back(line.str());
    }
  }
  return lines;
}

}  // namespace silodem::studies
