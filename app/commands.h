#pragma once
// The subcommands of silodem, each a plain function returning the process exit code:
// 0 success, 1 a study that failed as configured, 2 bad input (config, output folder, packing
// or checkpoint file), 3 numerical failure (the last good checkpoint is kept), and 128 + the
// signal number (130 SIGINT, 143 SIGTERM) when a signal stopped a run after writing its
// checkpoint: `silodem resume DIR` continues it.
#include <string>
#include <vector>

namespace silodem::app {

constexpr int kExitOk = 0, kExitFailed = 1, kExitBadInput = 2, kExitNumerical = 3;

struct RunOptions {
  std::string study, preset = "quick", configFile, outDir;
  std::vector<std::string> sets;
  int threads = 0;
  bool threadsGiven = false;  // --threads given: overrides the config's (and must be 1 to 256)
  bool outGiven = false;      // --out given, even as "" (refused): else a fresh ./silodem-out/ folder
  bool render = true;
  bool quiet = false;
};

struct ResumeOptions {
  std::string dir;
  bool noRender = false;  // skip figures even if the run was started with them
  bool quiet = false;
};

int runCommand(const RunOptions& options);
int resumeCommand(const ResumeOptions& options);
int defaultCommand(bool quiet);  // the quick upward and downward sweeps
int listCommand();
// The preset's config as JSON, or with `fields` one line per field (value, unit, help).
int showCommand(const std::string& study, const std::string& preset, bool fields);
int configReferenceCommand();  // docs/config.md, generated from the table of config fields
// 0 done, 1 nothing (or not everything) could be written, 2 a damaged or missing input (the
// file named) or a folder another process is running in.
int renderCommand(const std::string& dir, bool quiet);

struct BenchOptions;
// Throws ConfigError naming the option: grain counts, steps and thread counts out of range, a
// --write-lammps path that cannot be written.
void validateBenchOptions(const BenchOptions& options);

// Stop requests: the SIGINT/SIGTERM handler (main.cpp) calls requestStop(signo), which is
// async-signal-safe; running studies poll stopSignal() between chunks of steps, write a
// checkpoint and stop.
void requestStop(int signo);
int stopSignal();  // 0: none yet

}  // namespace silodem::app
