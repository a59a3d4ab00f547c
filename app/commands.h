#pragma once
// The subcommands of silodem, each a plain function returning the process exit code:
// 0 success, 1 a study that failed as configured, 2 bad input, 3 numerical failure.
#include <string>
#include <vector>

namespace silodem::app {

constexpr int kExitOk = 0, kExitFailed = 1, kExitBadInput = 2, kExitNumerical = 3;

struct RunOptions {
  std::string study, preset = "quick", configFile, outDir;
  std::vector<std::string> sets;
  int threads = 0;  // 0: keep the config's
  bool render = true;
  bool quiet = false;
};

int runCommand(const RunOptions& options);
int defaultCommand(bool quiet);  // the quick upward and downward sweeps
int listCommand();
int showCommand(const std::string& study, const std::string& preset);
int renderCommand(const std::string& dir, bool quiet);

}  // namespace silodem::app
