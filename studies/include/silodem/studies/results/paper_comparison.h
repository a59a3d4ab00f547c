#pragma once
// The paper's results (docs/physics.md, "The paper's numbers") set beside a study's: for each
// claim the paper makes that a sweep can test, the paper's number or words, ours with its
// standard error over replicas, the scale ours came from, and a verdict with its reason.
// Verdicts are computed, never tuned: "agrees", "differs", or "not comparable" (another
// scale, a wall that did not move as far, or a difference within the noise of the replicas).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/results/study_result.h"

namespace silodem::studies {

// Rows for the pour and sweep studies' claims; none for other studies. `n` and `radius` are
// the study's packing.n and packing.radius.
PaperComparison compareWithPaper(const StudyResult& result, int n, double radius);

}  // namespace silodem::studies
