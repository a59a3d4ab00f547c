#pragma once
// silodem compare A B [C ...]: finished results of one study kind side by side.
#include <string>
#include <vector>

namespace silodem::app {

struct CompareOptions {
  std::vector<std::string> dirs;  // result folders; the first is the reference
  std::string outDir;             // compare.json, compare.html, figures/; default ./silodem-out/compare-<time>
  bool outGiven = false;
  bool render = true;
  bool quiet = false;
};

// Prints the table of headline numbers and their differences, writes compare.json (and, built
// with render, the overlay figures and compare.html). Exit 2 for a folder that is missing,
// unreadable, unfinished, a tradeoff, or of another study kind than the first (named, with why).
int compareCommand(const CompareOptions& options);

}  // namespace silodem::app
