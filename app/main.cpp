// silodem: the command-line front end. Parses arguments, then hands typed options on.
#include <csignal>
#include <cstdio>
#include <new>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include "bench.h"
#include "index_keeper.h"
#include "bench_savings.h"
#include "commands.h"
#include "compare_command.h"
#include "lammps_commands.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/state_file.h"

namespace {

// First SIGINT/SIGTERM: ask the running study to checkpoint and stop (it polls between chunks
// of a few hundred steps). SA_RESETHAND restores the default action, so a second one kills.
void onStopSignal(int signo) {
  silodem::app::requestStop(signo);
  const char msg[] = "\nsilodem: stopping after the next checkpoint (signal again to abort at once)\n";
  const ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
}

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// Parses the command line and runs the subcommand; main() maps what escapes.
int dispatch(int argc, char** argv) {
  using namespace silodem::app;
  CLI::App app{"silodem: granular packings with moving side walls (DEM).\n"
               "Without a subcommand: the quick upward and downward wall sweeps into ./silodem-out/"};
  app.require_subcommand(0, 1);
  bool quiet = false;
  app.add_flag("--quiet,-q", quiet, "no progress output");

  RunOptions run;
  CLI::App* runCmd = app.add_subcommand("run", "run a study");
  runCmd->add_option("study", run.study, "study name (see `silodem list`)")->required();
  runCmd->add_option("--preset,-p", run.preset, "preset (quick, paper, tiny, ...)");
  runCmd->add_option("--config,-c", run.configFile, "JSON file overriding the preset");
  runCmd->add_option("--set,-s", run.sets, "override one key: key.path=value (repeatable)");
  runCmd->add_option("--threads,-j", run.threads, "OpenMP threads");
  runCmd->add_option("--out,-o", run.outDir, "output folder (default ./silodem-out/<study>-<time>)");
  runCmd->add_flag("--no-render", "skip figures and report");
  runCmd->add_flag("--quiet,-q", run.quiet, "no progress output");

  ResumeOptions resume;
  CLI::App* resumeCmd = app.add_subcommand("resume", "continue an interrupted run from its last checkpoint");
  resumeCmd->add_option("dir", resume.dir, "the run folder (holding checkpoint.state)")->required();
  resumeCmd->add_flag("--no-render", resume.noRender, "skip figures and report");
  resumeCmd->add_flag("--quiet,-q", resume.quiet, "no progress output");

  std::string showStudy, showPreset = "quick";
  bool showFields = false;
  CLI::App* showCmd = app.add_subcommand("show", "print a study's resolved config as JSON");
  showCmd->add_option("study", showStudy)->required();
  showCmd->add_option("--preset,-p", showPreset);
  showCmd->add_flag("--fields", showFields, "one line per field instead: its value, unit and help");

  CLI::App* referenceCmd =
      app.add_subcommand("config-reference", "print the reference of every config field (docs/config.md) as Markdown");

  CLI::App* listCmd = app.add_subcommand("list", "list studies and presets");

  CompareOptions compare;
  CLI::App* compareCmd =
      app.add_subcommand("compare", "finished results of one study kind side by side, with their differences");
  compareCmd->add_option("dirs", compare.dirs, "two or more result folders; the first is the reference")->required();
  compareCmd->add_option("--out,-o", compare.outDir, "output folder (default ./silodem-out/compare-<time>)");
  compareCmd->add_flag("--no-render", "skip the figures and compare.html");

  std::string renderDir;
  CLI::App* renderCmd = app.add_subcommand("render", "re-render figures and report of a finished run");
  renderCmd->add_option("dir", renderDir, "result folder")->required();

  std::string indexFolder = kDefaultOutputFolder;
  CLI::App* indexCmd = app.add_subcommand("index", "write FOLDER/index.html: every run in an output folder, on one page");
  indexCmd->add_option("folder", indexFolder, "output folder (default ./silodem-out)");

  ExportOptions exportOpt;
  CLI::App* exportCmd = app.add_subcommand("export", "write a study as input for another engine");
  exportCmd->require_subcommand(1);
  CLI::App* exportLammps =
      exportCmd->add_subcommand("lammps", "a LAMMPS deck: packings, one input a wall run, a manifest (docs/lammps.md)");
  exportLammps->add_option("study", exportOpt.study, "study name (upward-sweep, downward-sweep)")->required();
  exportLammps->add_option("--preset,-p", exportOpt.preset, "preset (quick, paper, tiny, ...)");
  exportLammps->add_option("--config,-c", exportOpt.configFile, "JSON file overriding the preset");
  exportLammps->add_option("--set,-s", exportOpt.sets, "override one key: key.path=value (repeatable)");
  exportLammps->add_option("--out,-o", exportOpt.outDir, "folder to write the deck into")->required();
  exportLammps->add_option("--cache", exportOpt.cacheDir, "packing cache (default ./silodem-out/packings)");
  exportLammps->add_flag("--no-preload", "start the wall program from the data file as it is, with no tangential springs");
  exportLammps->add_flag("--lammps-pour",
                         "LAMMPS pours the packings too (fix pour, onto silodem's base); the runs start from its restart");

  ImportOptions importOpt;
  CLI::App* importCmd = app.add_subcommand("import", "measure a study another engine ran");
  importCmd->require_subcommand(1);
  CLI::App* importLammps =
      importCmd->add_subcommand("lammps", "read the dumps of an exported deck into result.json, figures and report");
  importLammps->add_option("dir", importOpt.exportDir, "the folder `silodem export lammps` wrote, after LAMMPS ran")
      ->required();
  importLammps->add_option("--out,-o", importOpt.outDir, "result folder (default ./silodem-out/lammps-import-<time>)");
  importLammps->add_flag("--no-render", "skip figures and report");

  BenchOptions bench;
  CLI::App* b = app.add_subcommand("bench", "particle-steps per second on settled packings");
  b->add_option("--n", bench.smallN, "mobile grains in the R = 5 d packing");
  b->add_option("--large-n", bench.largeN, "mobile grains in the R = 10 d packing (0: skip)");
  b->add_option("--huge-n", bench.hugeN, "mobile grains in the R = 20 d packing (0: skip; 100000 for the size sweep)");
  b->add_option("--steps", bench.steps, "timed steps per measurement");
  b->add_option("--threads", bench.threads, "thread counts to time");
  b->add_option("--variant", bench.variant, "scene: paper or frictionless")
      ->check(CLI::IsMember({"paper", "frictionless"}));
  b->add_option("--write-lammps", bench.lammpsData, "write the small packing as a LAMMPS data file");
  b->add_flag("--json", bench.json, "print JSON");
  b->add_flag("--fixed-team", bench.fixedTeam,
              "always step on all --threads (by default the engine runs on one thread while that is faster)");
  b->add_flag("--savings", bench.savings,
              "time what is saved by skipping work a scene does not need (friction, rotation, base pairs, "
              "measurements)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (*runCmd) {
    run.render = runCmd->count("--no-render") == 0;
    run.threadsGiven = runCmd->count("--threads") > 0;
    run.outGiven = runCmd->count("--out") > 0;
    run.quiet = run.quiet || quiet;
    installStopHandlers();
    return runCommand(run);
  }
  if (*resumeCmd) {
    resume.quiet = resume.quiet || quiet;
    installStopHandlers();
    return resumeCommand(resume);
  }
  if (*showCmd) return showCommand(showStudy, showPreset, showFields);
  if (*referenceCmd) return configReferenceCommand();
  if (*listCmd) return listCommand();
  if (*renderCmd) return renderCommand(renderDir, quiet);
  if (*indexCmd) return indexCommand(indexFolder);
  if (*compareCmd) {
    compare.outGiven = compareCmd->count("--out") > 0;
    compare.render = compareCmd->count("--no-render") == 0;
    compare.quiet = quiet;
    return compareCommand(compare);
  }
  if (*exportLammps) {
    exportOpt.preload = exportLammps->count("--no-preload") == 0;
    exportOpt.lammpsPour = exportLammps->count("--lammps-pour") > 0;
    exportOpt.quiet = quiet;
    return exportLammpsCommand(exportOpt);
  }
  if (*importLammps) {
    importOpt.outGiven = importLammps->count("--out") > 0;
    importOpt.render = importLammps->count("--no-render") == 0;
    importOpt.quiet = quiet;
    return importLammpsCommand(importOpt);
  }
  if (*b) {
    validateBenchOptions(bench);
    return bench.savings ? runSavings(bench) : runBench(bench);
  }
  installStopHandlers();
  return defaultCommand(quiet);
}

}  // namespace

// No input may end the program with an uncaught exception (once a directory as --config threw
// std::ios_failure, bench --n 1e9 std::bad_alloc): what a command did not map to an exit code
// itself is mapped here, with a message.
int main(int argc, char** argv) {
  using namespace silodem;
  try {
    return dispatch(argc, argv);
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return app::kExitBadInput;
  } catch (const studies::StateFileError& e) {
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return app::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "silodem: out of memory (a bound on the input is missing: please report it)\n");
    return app::kExitFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silodem: failed: %s\n", e.what());
    return app::kExitFailed;
  } catch (...) {
    std::fprintf(stderr, "silodem: failed with an unknown error\n");
    return app::kExitFailed;
  }
}
