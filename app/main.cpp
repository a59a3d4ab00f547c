// silodem: the command-line front end. Parses and validates, then hands typed configs on.
#include <CLI/CLI.hpp>

#include "bench.h"

int main(int argc, char** argv) {
  CLI::App app{"silodem: granular packings with moving side walls (DEM)"};
  app.require_subcommand(0, 1);
  silodem::app::BenchOptions bench;
  CLI::App* b = app.add_subcommand("bench", "particle-steps per second on settled packings");
  b->add_option("--n", bench.smallN, "mobile grains in the R = 5 d packing");
  b->add_option("--large-n", bench.largeN, "mobile grains in the R = 10 d packing (0: skip)");
  b->add_option("--steps", bench.steps, "timed steps per measurement");
  b->add_option("--threads", bench.threads, "thread counts to time");
  b->add_option("--variant", bench.variant, "scene: paper or frictionless")->check(CLI::IsMember({"paper", "frictionless"}));
  b->add_option("--write-lammps", bench.lammpsData, "write the small packing as a LAMMPS data file");
  b->add_flag("--json", bench.json, "print JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (*b) return silodem::app::runBench(bench);
  return silodem::app::runBench(bench);
}
