#pragma once
// The tradeoff study's advice in words (tradeoff.h): per tolerance and headline quantity, how
// far each sweep's setting may go from its reference while its error stays surely within the
// tolerance, and how many replicas would decide it where the noise does not.
#include <string>
#include <vector>

#include "silodem/studies/results/tradeoff_result.h"

namespace silodem::studies {

// Lines such as "for kappa after relaxation within 5 %: dt at most 2e-4 tau (dt = 4.5e-4 tau is
// off by 7 % +- 2 %), k_n at least 2e4 mg/d, ...; one run scatters by 14 %, so deciding 5 %
// takes about 64 runs a setting (this grid: 3)". A setting counts as within a tolerance only
// when its error plus twice its uncertainty is; where the replicas cannot tell, the line says
// so. From result.runs (their errors and uncertainties), result.noiseFloor and
// result.base.replicas; exposed so that a stored result can be re-summarised with other
// tolerances.
std::vector<std::string> tradeoffRecommendations(const TradeoffResult& result, const std::vector<double>& tolerances);

}  // namespace silodem::studies
