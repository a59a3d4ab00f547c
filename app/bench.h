#pragma once
// `silodem bench`: particle-steps per second of the engine on settled packings.
#include <string>
#include <vector>

namespace silodem::app {

struct BenchOptions {
  int smallN = 3000;        // mobile grains in the R = 5 d packing
  int largeN = 20000;       // mobile grains in the R = 10 d packing; 0 skips it
  int hugeN = 0;            // mobile grains in the R = 20 d packing (the size sweep's 100,000); 0 skips it
  int steps = 2000;         // timed steps per measurement
  std::vector<int> threads{1, 2};
  bool json = false;
  std::string lammpsData;   // if set: write the small packing as a LAMMPS data file
  std::string variant = "paper";  // "paper", "frictionless": which scene to time
  std::string cacheDir = "silodem-out/bench-cache";  // settled packings kept here; empty: none
  bool fixedTeam = false;   // always step on every thread (no switch to one on a busy machine)
  bool savings = false;     // time what skipping unneeded work saves instead (bench_savings.h)
};

int runBench(const BenchOptions& options);

}  // namespace silodem::app
