#pragma once
// Statistics over replicas: K independent packings (seeds seed .. seed + K - 1), each run
// through the same wall programs. A headline number is reported as the mean over the
// replicas, its standard error, K and the K values; a series as mean and standard error at
// each sample of a common wall-distance grid. docs/physics.md, "Replicas and uncertainties".
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/wall_run_result.h"

namespace silodem::studies {

// The mean and standard error of the finite values among `values` (a failed fit gives NaN);
// `count` says how many were finite. The standard error is s / sqrt(count) with s the sample
// standard deviation (n - 1): NaN when fewer than two values are finite.
struct ReplicaStat {
  double mean = kNoValue, sem = kNoValue;
  int count = 0;
  std::vector<double> values;  // all K, NaN kept (null in JSON)
};
ReplicaStat replicaStat(const std::vector<double>& values);

// The two-sided 95 % point of Student's t with `dof` degrees of freedom (12.7 for 1, 4.30 for
// 2, ... 1.96 for many): how many standard errors a mean of few replicas must lie from a value
// to differ from it. A standard error from K replicas has K - 1 degrees of freedom, so with
// K = 2 a difference needs 12.7 of them.
double studentT95(int dof);

// {"mean": {"value", "unit"}, "sem": {...}, "count": n, "values": {"values", "unit"}}.
nlohmann::json toJson(const ReplicaStat& s, const std::string& unit);
ReplicaStat replicaStatFromJson(const nlohmann::json& j);

// One wall speed over all replicas.
struct SpeedSummary {
  std::string label;
  double wallVelocity = kNoValue, moveDistance = kNoValue;
  int replicas = 0;
  std::vector<ReplicaStat> headlines;  // one per headlineFields(), in that order
  const ReplicaStat& operator[](double RunSummary::*member) const;
};
// `perReplica`: the same speed's summary from each replica, in replica order.
SpeedSummary summarizeSpeed(const std::vector<RunSummary>& perReplica);
nlohmann::json toJson(const SpeedSummary& s);
SpeedSummary speedSummaryFromJson(const nlohmann::json& j);

// The apparent mass and saturation stress while the wall moves, mean and standard error over
// replicas at each sample. Every replica samples the movement on the same steps, so the wall
// distances agree; the band keeps the samples all replicas have.
struct SeriesBand {
  std::vector<double> wallDistance;
  std::vector<double> apparentMassMean, apparentMassSem, saturationMean, saturationSem;
};
SeriesBand seriesBand(const std::vector<const SeriesResult*>& perReplica);
nlohmann::json toJson(const SeriesBand& b);
SeriesBand seriesBandFromJson(const nlohmann::json& j);

}  // namespace silodem::studies
