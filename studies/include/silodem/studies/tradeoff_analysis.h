#pragma once
// The tradeoff study's statistics (tradeoff.h), as plain functions of its typed results: what a
// setting's replicas add up to, each run's error against the reference of its sweep and how
// well that error is known, the noise of a single run, and the Pareto fronts of cost against
// error. No simulation here, so each can be checked on hand-made runs.
//
// Values without a number stay NaN throughout: an error against a reference of 0, a mean over
// replicas of which one has no value, a fit that failed.
#include <map>
#include <string>
#include <vector>

#include "silodem/studies/results/tradeoff_quantities.h"
#include "silodem/studies/results/tradeoff_result.h"

namespace silodem::studies {

// From run.replicas: the run's status (the first replica's that is not "ok"), and for an ok run
// its cost of one run (the mean over replicas), the replica means of every result the first
// replica has and their standard errors. A quantity is only as good as its worst replica: one
// without a value voids the mean.
void summariseReplicas(TradeoffRun& run);

// The standard error of the mean difference between paired replicas (the same nudge) of two
// runs; NaN unless both have the same nudges, at least two, and every value. `bySize`:
// quantities that scale with R are divided by the run's R first.
double pairedSem(const TradeoffRun& a, const TradeoffRun& b, const TradeoffQuantityDef& q, bool bySize);

// Sets every run's errors against the reference of its sweep (replica runs: against the base
// run) and their one-sigma uncertainty: from paired replicas where both runs have them, else
// from the standard errors of the two means. Restitution's error is its worst impact phase's;
// energy drift's is the drift itself. A run without an ok reference gets no errors.
void fillErrors(std::vector<TradeoffRun>& runs);

// The noise of one run, from the errors fillErrors set: each replica run's errors by tag, and
// over the nudged replicas of the base (or, with several replicas a setting, the base run's own
// replicas against its first) the largest and the rms single-run error per quantity.
TradeoffNoiseFloor noiseFloor(const std::vector<TradeoffRun>& runs);

// With one run a setting there are no standard errors: each error's uncertainty becomes the
// noise of one run, the rms of the nudged replicas (plus another seed's for the size sweep,
// whose runs come from different pours). An error of exactly 0 (the reference itself, a skin)
// is an identical result and stays exact.
void noiseUncertainty(std::vector<TradeoffRun>& runs, const TradeoffNoiseFloor& floor);

// Per quantity, the runs no cheaper run beats on error, by increasing cost. Replica runs,
// failed runs, repeats of another run and errors of exactly 0 (a run equal to its reference:
// it says nothing about accuracy, and would end every front at no cost) take no part.
std::map<std::string, std::vector<TradeoffParetoPoint>> paretoFronts(const std::vector<TradeoffRun>& runs);

// All of the above on result.runs, in that order: errors, noise floor, (with
// result.base.replicas == 1) noise uncertainties, Pareto fronts.
void analyseTradeoff(TradeoffResult& result);

}  // namespace silodem::studies
