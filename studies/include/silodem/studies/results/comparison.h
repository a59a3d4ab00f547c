#pragma once
// Two or more finished results of the same study kind side by side (silodem compare): the
// headline numbers of each, their differences from the first, and whether each difference is
// beyond its combined uncertainty. Plain functions of the typed results.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/study_result.h"

namespace silodem::studies {

// One number in every result: the value (mean over replicas) and standard error of each, and
// each result's difference from the first with sigma = sqrt(sem_first^2 + sem_other^2) and
// z = difference / sigma. Without a standard error on both sides (one replica) sigma and z are
// NaN: the difference cannot be judged.
struct ComparedNumber {
  std::string group;  // "initial packing" or a wall speed's label
  std::string key, unit;
  std::vector<ReplicaStat> stats;  // one per result
  std::vector<double> difference, sigma, z;  // one per result; the first's are 0 / NaN
  // |z| > 2 for some result: a difference beyond two standard errors.
  bool beyondTwoSigma() const;
};

struct ConfigDifference {
  std::string key;                  // dotted path, e.g. "packing.replicas"
  std::vector<nlohmann::json> values;  // one per result (null where a result has none)
};

struct Comparison {
  std::string study;
  std::vector<std::string> names;  // the result folders, as given
  std::vector<ConfigDifference> config;
  std::vector<ComparedNumber> numbers;
  // Wall speeds of the first result that another lacks (compared only where all have them).
  std::vector<std::string> unmatched;
};

// Throws ResultFormatError when fewer than two results are given or their study kinds differ
// (naming both). Speeds are matched by wall velocity.
Comparison compareResults(const std::vector<std::string>& names, const std::vector<StudyResult>& results);

nlohmann::json toJson(const Comparison& c);

}  // namespace silodem::studies
