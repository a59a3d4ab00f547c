#pragma once
// `silodem bench --savings`: the measured savings of modelling only what a scene requires.
#include "bench.h"

namespace silodem::app {

int runSavings(const BenchOptions& options);

}  // namespace silodem::app
