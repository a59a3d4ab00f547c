#include "silodem/studies/results/replica_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "silodem/studies/json_units.h"

namespace silodem::studies {

using nlohmann::json;

ReplicaStat replicaStat(const std::vector<double>& values) {
  ReplicaStat s;
  s.values = values;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++s.count;
    }
  if (s.count == 0) return s;
  s.mean = sum / s.count;
  if (s.count < 2) return s;
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  s.sem = std::sqrt(ss / (s.count - 1) / s.count);
  return s;
}

double studentT95(int dof) {
  static const double kT[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                              2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                              2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return kNoValue;
  if (dof <= 30) return kT[dof - 1];
  return dof <= 60 ? 2.000 : dof <= 120 ? 1.980 : 1.960;
}

json toJson(const ReplicaStat& s, const std::string& unit) {
  return {{"mean", quantity(s.mean, unit)},
          {"sem", quantity(s.sem, unit)},
          {"count", s.count},
          {"values", quantities(s.values, unit)}};
}

ReplicaStat replicaStatFromJson(const json& j) {
  ReplicaStat s;
  s.mean = readQuantity(j, "mean");
  s.sem = readQuantity(j, "sem");
  s.count = readMember<int>(j, "count");
  s.values = readQuantities(j, "values");
  return s;
}

const ReplicaStat& SpeedSummary::operator[](double RunSummary::*member) const {
  const auto& f = headlineFields();
  for (size_t k = 0; k < f.size() && k < headlines.size(); ++k)
    if (f[k].member == member) return headlines[k];
  throw std::out_of_range("SpeedSummary: no such headline number");
}

SpeedSummary summarizeSpeed(const std::vector<RunSummary>& perReplica) {
  SpeedSummary s;
  s.replicas = static_cast<int>(perReplica.size());
  if (perReplica.empty()) return s;
  s.label = perReplica.front().label;
  s.wallVelocity = perReplica.front().wallVelocity;
  s.moveDistance = perReplica.front().moveDistance;
  for (const HeadlineField& f : headlineFields()) {
    std::vector<double> v;
    for (const RunSummary& r : perReplica) v.push_back(r.*f.member);
    s.headlines.push_back(replicaStat(v));
  }
  return s;
}

json toJson(const SpeedSummary& s) {
  json j = {{"label", s.label},
            {"wall_velocity", quantity(s.wallVelocity, "d/tau")},
            {"move_distance", quantity(s.moveDistance, "d")},
            {"replicas", s.replicas}};
  const auto& f = headlineFields();
  for (size_t k = 0; k < f.size() && k < s.headlines.size(); ++k) j[f[k].key] = toJson(s.headlines[k], f[k].unit);
  return j;
}

SpeedSummary speedSummaryFromJson(const json& j) {
  SpeedSummary s;
  s.label = readMember<std::string>(j, "label");
  s.wallVelocity = readQuantity(j, "wall_velocity");
  s.moveDistance = readQuantity(j, "move_distance");
  s.replicas = readMember<int>(j, "replicas");
  for (const HeadlineField& f : headlineFields())
    s.headlines.push_back(readingPart(f.key, [&] { return replicaStatFromJson(j.at(f.key)); }));
  return s;
}

SeriesBand seriesBand(const std::vector<const SeriesResult*>& perReplica) {
  SeriesBand b;
  if (perReplica.empty()) return b;
  // The movement samples of each replica, in order.
  std::vector<std::vector<size_t>> moving(perReplica.size());
  size_t common = SIZE_MAX;
  for (size_t r = 0; r < perReplica.size(); ++r) {
    const SeriesResult& s = *perReplica[r];
    for (size_t k = 0; k < s.size(); ++k)
      if (s.phase[k] == "move") moving[r].push_back(k);
    common = std::min(common, moving[r].size());
  }
  for (size_t i = 0; i < common; ++i) {
    std::vector<double> am, sat;
    for (size_t r = 0; r < perReplica.size(); ++r) {
      am.push_back(perReplica[r]->apparentMass[moving[r][i]]);
      sat.push_back(perReplica[r]->saturationStress[moving[r][i]]);
    }
    const ReplicaStat a = replicaStat(am), s = replicaStat(sat);
    b.wallDistance.push_back(perReplica[0]->wallDistance[moving[0][i]]);
    b.apparentMassMean.push_back(a.mean);
    b.apparentMassSem.push_back(a.sem);
    b.saturationMean.push_back(s.mean);
    b.saturationSem.push_back(s.sem);
  }
  return b;
}

json toJson(const SeriesBand& b) {
  return {{"wall_distance", quantities(b.wallDistance, "d")},
          {"apparent_mass_mean", quantities(b.apparentMassMean, "1")},
          {"apparent_mass_sem", quantities(b.apparentMassSem, "1")},
          {"saturation_stress_mean", quantities(b.saturationMean, "mg/d^2")},
          {"saturation_stress_sem", quantities(b.saturationSem, "mg/d^2")}};
}

SeriesBand seriesBandFromJson(const json& j) {
  SeriesBand b;
  b.wallDistance = readQuantities(j, "wall_distance");
  b.apparentMassMean = readQuantities(j, "apparent_mass_mean");
  b.apparentMassSem = readQuantities(j, "apparent_mass_sem");
  b.saturationMean = readQuantities(j, "saturation_stress_mean");
  b.saturationSem = readQuantities(j, "saturation_stress_sem");
  for (size_t n : {b.apparentMassMean.size(), b.apparentMassSem.size(), b.saturationMean.size(), b.saturationSem.size()})
    if (n != b.wallDistance.size()) throw ResultFormatError("the band's arrays differ in length");
  return b;
}

}  // namespace silodem::studies
