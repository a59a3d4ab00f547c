#pragma once
// The figures and page of `silodem compare`: results of one study kind overlaid (the sweep's
// headline numbers against the wall speed with their error bars, the apparent mass against the
// wall distance with its band, and the stress profiles of matching snapshots), and
// compare.html with the configs' differences and the table of differences.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "silodem/studies/results/comparison.h"

namespace silodem::render {

// Writes <outDir>/figures/compare-*.png and <outDir>/compare.html; returns the files written.
// A figure that cannot be drawn is skipped and told to `log`.
std::vector<std::filesystem::path> renderComparison(const std::filesystem::path& outDir,
                                                    const studies::Comparison& comparison,
                                                    const std::vector<studies::StudyResult>& results,
                                                    const std::function<void(const std::string&)>& log = {});

}  // namespace silodem::render
