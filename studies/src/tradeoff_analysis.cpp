#include "silodem/studies/tradeoff_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "silodem/studies/results/replica_stats.h"

namespace silodem::studies {

namespace {

double normalised(const TradeoffRun& run, const TradeoffQuantityDef& q, bool bySize, double v) {
  if (bySize && q.perR && run.setting) v /= run.setting->scene.radius;
  return v;
}

bool isReplicaSweep(const TradeoffRun& r) { return r.sweep == "replica"; }

// The reference of run r: the last run of its sweep marked as the reference; for replica runs,
// the base run.
const TradeoffRun* referenceOf(const TradeoffRun& r, const std::vector<TradeoffRun>& runs) {
  const TradeoffRun* ref = nullptr;
  for (const TradeoffRun& c : runs)
    if (isReplicaSweep(r) ? c.isBase : (c.sweep == r.sweep && c.reference)) ref = &c;
  return ref;
}

}  // namespace

void summariseReplicas(TradeoffRun& run) {
  const std::vector<TradeoffReplica>& reps = run.replicas;
  run.status = reps.empty() ? "no replica ran" : "ok";
  for (const TradeoffReplica& r : reps)
    if (!r.ok()) {
      run.status = r.status;
      break;
    }
  if (!run.ok()) return;
  double secs = 0;
  int64_t steps = 0;
  for (const TradeoffReplica& r : reps) {
    secs += r.wallSeconds;
    steps += r.particleSteps;
  }
  const double m = static_cast<double>(reps.size());
  run.wallSeconds = secs / m;
  run.particleSteps = static_cast<int64_t>(std::llround(steps / m));
  run.particleStepsPerSecond = steps / std::max(secs, 1e-9);
  run.relaxedToThreshold = reps[0].relaxedToThreshold;
  for (const auto& [key, first] : reps[0].results) {
    std::vector<double> values;
    for (const TradeoffReplica& r : reps) values.push_back(valueAt(r.results, key));
    const ReplicaStat stat = replicaStat(values);
    const bool every = stat.count == static_cast<int>(reps.size());
    run.results[key] = every ? finiteOrNoValue(stat.mean) : kNoValue;
    run.resultsSem[key] = every ? finiteOrNoValue(stat.sem) : kNoValue;
  }
}

double pairedSem(const TradeoffRun& a, const TradeoffRun& b, const TradeoffQuantityDef& q, bool bySize) {
  const std::vector<TradeoffReplica>& ra = a.replicas;
  const std::vector<TradeoffReplica>& rb = b.replicas;
  if (q.model || ra.size() != rb.size() || ra.size() < 2) return kNoValue;
  std::vector<double> d;
  for (size_t k = 0; k < ra.size(); ++k) {
    if (ra[k].nudge != rb[k].nudge || !ra[k].ok() || !rb[k].ok()) return kNoValue;
    const double x = valueAt(ra[k].results, q.key), y = valueAt(rb[k].results, q.key);
    if (!std::isfinite(x) || !std::isfinite(y)) return kNoValue;
    d.push_back(normalised(a, q, bySize, x) - normalised(b, q, bySize, y));
  }
  return replicaStat(d).sem;
}

void fillErrors(std::vector<TradeoffRun>& runs) {
  // Every run against the runs as they are: the references' errors change nothing here.
  for (TradeoffRun& r : runs) {
    const TradeoffRun* ref = referenceOf(r, runs);
    r.errors.clear();
    r.errorUncertainty.clear();
    r.errorsRelativeTo = ref ? ref->tag : "";
    if (!ref || !r.ok() || !ref->ok()) continue;
    const bool bySize = r.sweep == "size";
    for (const TradeoffQuantityDef& q : tradeoffQuantities()) {
      const double v = normalised(r, q, bySize, valueAt(r.results, q.key));
      const double v0 = normalised(*ref, q, bySize, valueAt(ref->results, q.key));
      double e = q.raw ? std::fabs(v) : std::fabs(v - v0) / std::fabs(v0);
      if (std::string(q.key) == "restitution" && std::isfinite(r.restitutionMin) && std::isfinite(r.restitutionMax))
        // What one impact may get: the worst phase, against the reference's mean.
        e = std::max(std::fabs(r.restitutionMin - v0), std::fabs(r.restitutionMax - v0)) / std::fabs(v0);
      r.errors[q.key] = finiteOrNoValue(e);
      const double s = normalised(r, q, bySize, valueAt(r.resultsSem, q.key));
      const double s0 = normalised(*ref, q, bySize, valueAt(ref->resultsSem, q.key));
      double u = q.raw ? s : std::sqrt(s * s + s0 * s0) / std::fabs(v0);
      // Replicas with the same nudges are pairs: the spread of their differences is what the
      // comparison is uncertain by (zero where a setting changes nothing, such as the skin, and
      // for the reference against itself).
      const double paired = q.raw ? kNoValue : pairedSem(r, *ref, q, bySize);
      if (std::isfinite(paired)) u = paired / std::fabs(v0);
      if (q.model) u = 0;
      r.errorUncertainty[q.key] = finiteOrNoValue(u);
    }
  }
}

TradeoffNoiseFloor noiseFloor(const std::vector<TradeoffRun>& runs) {
  TradeoffNoiseFloor floor;
  std::map<std::string, std::pair<double, int>> squares;  // sum of squares, count
  auto note = [&](const char* key, double e) {
    if (!std::isfinite(e)) return;
    const auto seen = floor.nudgedMax.find(key);
    floor.nudgedMax[key] = std::max(seen == floor.nudgedMax.end() ? 0.0 : seen->second, e);
    squares[key].first += e * e;
    squares[key].second += 1;
  };
  for (const TradeoffRun& r : runs) {
    if (isReplicaSweep(r)) {
      floor.replicaErrors[r.tag] = r.errors;
      if (r.tag.find("nudged") == std::string::npos) continue;  // another seed: another pour
      for (const TradeoffQuantityDef& q : tradeoffQuantities())
        if (!q.model) note(q.key, r.error(q.key));
    } else if (r.isBase && r.ok() && r.replicas.size() > 1) {
      const std::vector<TradeoffReplica>& reps = r.replicas;
      for (const TradeoffQuantityDef& q : tradeoffQuantities()) {
        const double x0 = valueAt(reps[0].results, q.key);
        if (q.model || !std::isfinite(x0)) continue;
        for (size_t k = 1; k < reps.size(); ++k) {
          const double x = valueAt(reps[k].results, q.key);
          if (std::isfinite(x)) note(q.key, std::fabs(x - x0) / std::fabs(x0));
        }
      }
    }
  }
  for (const auto& [key, v] : squares) floor.nudgedRms[key] = std::sqrt(v.first / v.second);
  return floor;
}

void noiseUncertainty(std::vector<TradeoffRun>& runs, const TradeoffNoiseFloor& floor) {
  const auto seed = floor.replicaErrors.find("seed+1");
  for (TradeoffRun& r : runs) {
    if (isReplicaSweep(r) || r.errors.empty()) continue;
    for (const TradeoffQuantityDef& q : tradeoffQuantities()) {
      const double e = r.error(q.key);
      if (q.model || !std::isfinite(e)) continue;
      double u = valueAt(floor.nudgedRms, q.key);
      const double sd = seed == floor.replicaErrors.end() ? kNoValue : valueAt(seed->second, q.key);
      if (r.sweep == "size" && std::isfinite(sd)) u = std::sqrt(u * u + sd * sd);
      r.errorUncertainty[q.key] = e == 0 ? 0.0 : finiteOrNoValue(u);
    }
  }
}

std::map<std::string, std::vector<TradeoffParetoPoint>> paretoFronts(const std::vector<TradeoffRun>& runs) {
  std::map<std::string, std::vector<TradeoffParetoPoint>> out;
  for (const TradeoffQuantityDef& q : tradeoffQuantities()) {
    std::vector<TradeoffParetoPoint> points;
    for (const TradeoffRun& r : runs) {
      const double e = r.error(q.key);
      if (isReplicaSweep(r) || !r.ok() || r.duplicate() || !std::isfinite(e) || e == 0) continue;
      points.push_back({r.tag, r.wallSeconds, e});
    }
    std::sort(points.begin(), points.end(),
              [](const TradeoffParetoPoint& a, const TradeoffParetoPoint& b) { return a.wallSeconds < b.wallSeconds; });
    std::vector<TradeoffParetoPoint>& front = out[q.key];
    double best = std::numeric_limits<double>::infinity();
    for (const TradeoffParetoPoint& p : points)
      if (p.error < best) {
        best = p.error;
        front.push_back(p);
      }
  }
  return out;
}

void analyseTradeoff(TradeoffResult& result) {
  fillErrors(result.runs);
  result.noiseFloor = noiseFloor(result.runs);
  if (result.base.replicas == 1) noiseUncertainty(result.runs, result.noiseFloor);
  result.pareto = paretoFronts(result.runs);
}

}  // namespace silodem::studies
