#include "commands.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>

#include <unistd.h>

#include "bench.h"
#include "git_commit.h"
#include "index_keeper.h"
#include "output_checks.h"
#include "progress_printer.h"
#include "render_input.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/config_reference.h"
#include "silodem/studies/folder_lock.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/strict_json.h"
#include "silodem/studies/study.h"
#ifdef SILODEM_HAVE_RENDER
#include "silodem/render/study_renderer.h"
#endif

namespace silodem::app {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t gStopSignal = 0;

studies::Provenance provenance() {
  return {SILODEM_VERSION, kGitCommit, SILODEM_BUILD_TYPE};
}

// Runs one study session (fresh or resumed) and turns its outcome into an exit code.
int finishStudy(const std::function<void(studies::StudyOptions&)>& run, studies::StudyOptions so,
                const std::string& what, bool render, bool quiet) {
  ProgressPrinter printer(quiet);
  so.control.progress = [&](const studies::Progress& p) { printer(p); };
  so.control.stopRequested = [] { return gStopSignal != 0; };
  so.provenance = provenance();
  so.appData = {{"render", render}};
  const std::string outDir = so.outDir;
  try {
    run(so);
  } catch (const studies::StopRequested& e) {
    printer.finishLine();
    const int sig = gStopSignal ? static_cast<int>(gStopSignal) : SIGTERM;
    std::fprintf(stderr, "silodem: stopped by %s; %s\nsilodem: continue with: silodem resume %s\n",
                 sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal", e.what(), outDir.c_str());
    return 128 + sig;
  } catch (const studies::NumericalFailure& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: stopped, the run went numerically wrong: %s\n", e.what());
    return kExitNumerical;
  } catch (const studies::StateFileError& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  } catch (const studies::ConfigError& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    printer.finishLine();
    std::fprintf(stderr, "silodem: %s failed: %s\n", what.c_str(), e.what());
    return kExitFailed;
  }
  printer.finishLine();
  int rcode = kExitOk;
  if (render) rcode = renderCommand(outDir, quiet);
  std::printf("results: %s/result.json\n", outDir.c_str());
  if (render && rcode == kExitOk) {
    std::printf("figures: %s/figures/\n", outDir.c_str());
    std::printf("report:  %s/report.html\n", outDir.c_str());
  }
  return rcode;
}

// The checkpoint must belong to the run whose result.json is in the folder: a checkpoint of
// another study copied in once resumed, overwrote the completed result and left stale figures.
void checkCheckpointBelongs(const std::string& dir, const std::string& cpPath, const studies::ResolvedConfig& rc) {
  const std::string resultPath = dir + "/result.json";
  std::error_code ec;
  if (!fs::exists(resultPath, ec)) return;  // killed before the packing was measured
  nlohmann::json r;
  try {
    r = studies::parseStrictJson(studies::readFile(resultPath));
  } catch (const std::exception& e) {
    throw studies::StateFileError(resultPath + ": not a readable silodem result, so " + cpPath +
                                  " cannot be matched with it: " + e.what());
  }
  const std::string study = r.is_object() ? r.value("study", std::string("(none)")) : "(none)";
  const nlohmann::json config = r.is_object() ? r.value("config", nlohmann::json()) : nlohmann::json();
  if (study == rc.config.study && config == rc.json) return;
  throw studies::StateFileError(cpPath + ": belongs to another run: it continues a " + rc.config.study +
                                " run (config hash " + studies::configHash(rc.json) + "), but " + resultPath + " is a " +
                                study + " run (config hash " + studies::configHash(config) +
                                "); resume the folder it came from, or move it away");
}

}  // namespace

void validateBenchOptions(const BenchOptions& b) {
  // More grains than this take hours to pour and settle before the first timed step.
  constexpr long long kMaxBenchGrains = 1000000, kMaxBenchSteps = 1000000000;
  auto within = [](const char* field, long long v, long long lo, long long hi, const std::string& what) {
    if (v < lo || v > hi)
      throw studies::ConfigError(field, std::to_string(v),
                                 "an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + what);
  };
  within("--n", b.smallN, 1, kMaxBenchGrains, "");
  within("--large-n", b.largeN, 0, kMaxBenchGrains, " (0 skips the large packing)");
  within("--huge-n", b.hugeN, 0, kMaxBenchGrains, " (0 skips the R = 20 d packing)");
  within("--steps", b.steps, 1, kMaxBenchSteps, "");
  if (b.threads.empty()) throw studies::ConfigError("--threads", "[]", "at least one thread count");
  for (int t : b.threads) within("--threads", t, 1, 256, " (each thread count)");
  if (!b.lammpsData.empty()) checkOutputFile("--write-lammps", b.lammpsData);
}

int renderCommand(const std::string& dir, bool quiet) {
#ifdef SILODEM_HAVE_RENDER
  // Bad input (2) is told apart from a write that failed (1).
  std::unique_ptr<studies::FolderLock> lock;
  try {
    checkRenderInput(dir);
    // A run still in progress would have its report overwritten under it.
    lock = std::make_unique<studies::FolderLock>(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silodem: render: %s\n", e.what());
    return kExitBadInput;
  }
  std::string why = probeWritable(dir);
  std::error_code ec;
  const std::string figures = dir + "/figures";
  if (why.empty() && fs::exists(figures, ec))
    why = fs::is_directory(figures, ec) ? probeWritable(figures) : figures + " exists and is not a folder";
  if (!why.empty()) {
    std::fprintf(stderr, "silodem: render: %s: nothing written: %s\n", dir.c_str(), why.c_str());
    return kExitFailed;
  }
  try {
    render::RenderStudyOptions o;
    o.linkIndex = keepsIndex(dir);
    if (!quiet) o.log = [](const std::string& m) { std::fprintf(stderr, "render: %s\n", m.c_str()); };
    const auto files = render::renderStudy(dir, o);
    if (!quiet) std::fprintf(stderr, "render: %zu files written in %s\n", files.size(), dir.c_str());
    if (files.empty()) {
      std::fprintf(stderr, "silodem: render: %s: no figure or report could be written\n", dir.c_str());
      return kExitFailed;
    }
    updateIndexOf(dir, quiet);
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "silodem: render %s: %s\n", dir.c_str(), e.what());
    return kExitFailed;
  }
#else
  std::fprintf(stderr, "silodem: built without the render library (SILODEM_RENDER=OFF)\n");
  (void)dir; (void)quiet;
  return kExitFailed;
#endif
}

void requestStop(int signo) {
  if (gStopSignal == 0) gStopSignal = signo;
}

int stopSignal() { return static_cast<int>(gStopSignal); }

int runCommand(const RunOptions& o) {
  studies::ResolvedConfig rc;
  std::string outDir;
  try {
    std::vector<std::string> sets = o.sets;
    // One rule for --threads and --set threads: 0 is refused, not taken as "the default".
    if (o.threadsGiven) {
      if (o.threads < 1 || o.threads > 256)
        throw studies::ConfigError("--threads", std::to_string(o.threads), "an integer from 1 to 256");
      sets.push_back("threads=" + std::to_string(o.threads));
    }
    rc = studies::resolveConfig(o.study, o.preset, o.configFile, sets);
    outDir = o.outGiven ? o.outDir : freshOutDir(o.study);
    checkRunOutput(outDir);
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  } catch (const nlohmann::json::exception& e) {
    // Text that JSON cannot hold (bytes that are not UTF-8) in the study name or a --set.
    std::fprintf(stderr, "silodem: config error: the study name, --config or --set holds text that is not UTF-8: %s\n",
                 e.what());
    return kExitBadInput;
  }
  studies::StudyOptions so;
  so.outDir = outDir;
  so.packingCache = (fs::absolute(outDir).parent_path() / "packings").string();
  so.control.progressInterval = rc.config.progress_interval;
  return finishStudy([&](studies::StudyOptions& opt) { studies::runStudy(rc.config, opt); }, so,
                     o.study, o.render, o.quiet);
}

int resumeCommand(const ResumeOptions& o) {
  const std::string path = studies::checkpointPath(o.dir);
  std::error_code ec;
  if (!fs::is_directory(o.dir, ec)) {
    std::fprintf(stderr, "silodem: resume: %s: no such run folder%s\n", o.dir.c_str(),
                 ec ? (": " + ec.message()).c_str() : "");
    return kExitBadInput;
  }
  if (studies::FolderLock::heldElsewhere(o.dir)) {
    std::fprintf(stderr, "silodem: resume: %s: another silodem process is running in this folder; wait for it or stop it first\n",
                 o.dir.c_str());
    return kExitBadInput;
  }
  const bool hasCheckpoint = fs::symlink_status(path, ec).type() != fs::file_type::not_found && !ec;
  if (!hasCheckpoint) {
    std::string why = "no checkpoint to resume from";
    try {
      const nlohmann::json r = studies::parseStrictJson(studies::readFile(o.dir + "/result.json"));
      if (r.is_object() && r.value("complete", false)) why += " (" + o.dir + "/result.json says the run is complete)";
    } catch (const std::exception&) {
    }
    std::fprintf(stderr, "silodem: resume: %s: %s\n", path.c_str(), why.c_str());
    return kExitBadInput;
  }
  studies::CheckpointData cp;
  studies::ResolvedConfig rc;
  try {
    cp = studies::loadCheckpointFile(path);
    rc = studies::checkpointConfig(cp, path);
    checkCheckpointBelongs(o.dir, path, rc);
  } catch (const studies::StateFileError& e) {
    std::fprintf(stderr, "silodem: resume: %s\n", e.what());
    return kExitBadInput;
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: resume: %s: the checkpoint's config is refused: %s\n", path.c_str(), e.what());
    return kExitBadInput;
  }
  if (const std::string why = probeWritable(o.dir); !why.empty()) {
    std::fprintf(stderr, "silodem: resume: %s: %s\n", o.dir.c_str(), why.c_str());
    return kExitBadInput;
  }
  const nlohmann::json app = cp.header["study"].value("app", nlohmann::json::object());
  const bool render = !o.noRender && app.is_object() && app.contains("render") && app["render"] == true;
  if (!o.quiet) {
    // Replicas side by side keep a checkpoint a lane; the study's own file is at "start".
    const nlohmann::json& st = cp.header["study"];
    const int lanes = st.contains("lanes") && st["lanes"].is_number_integer() ? st["lanes"].get<int>() : 1;
    const std::string from = lanes > 1 ? "its lanes' checkpoints (" + std::to_string(lanes) + " replicas side by side)"
                                       : "its checkpoint (phase " + cp.header["phase"]["tag"].get<std::string>() + ")";
    std::fprintf(stderr, "silodem: resuming %s (preset %s) in %s from %s\n", rc.config.study.c_str(),
                 rc.config.preset.c_str(), o.dir.c_str(), from.c_str());
  }
  studies::StudyOptions so;
  so.outDir = o.dir;
  so.control.progressInterval = rc.config.progress_interval;
  return finishStudy([&](studies::StudyOptions& opt) { studies::resumeStudy(cp, opt); }, so, rc.config.study,
                     render, o.quiet);
}

int defaultCommand(bool quiet) {
  const char* studies[] = {"upward-sweep", "downward-sweep"};
  for (const char* study : studies) {
    RunOptions o;
    o.study = study;
    o.quiet = quiet;
    if (!quiet) std::fprintf(stderr, "silodem: running %s (preset quick)\n", study);
    const int rc = runCommand(o);
    std::error_code ec;
    if (rc == kExitOk && !gStopSignal && study == studies[1] &&
        fs::exists(fs::path(kDefaultOutputFolder) / "index.html", ec))
      std::printf("index:   %s/index.html (every run in the folder)\n", kDefaultOutputFolder);
    if (rc != kExitOk || gStopSignal) {
      // `resume` continues one study; say what else the default had still to run.
      if (study == studies[0])
        std::fprintf(stderr, "silodem: the default's second study has not run: silodem run %s\n", studies[1]);
      return rc;
    }
  }
  return kExitOk;
}

int listCommand() {
  for (const studies::StudyInfo& s : studies::listStudies())
    for (const studies::PresetInfo& p : s.presets)
      std::printf("%-16s --preset %-6s %s: %s\n", s.name.c_str(), p.name.c_str(), s.description.c_str(),
                  p.description.c_str());
  return kExitOk;
}

int showCommand(const std::string& study, const std::string& preset, bool fields) {
  try {
    const studies::ResolvedConfig rc = studies::resolveConfig(study, preset, "", {});
    if (fields) std::cout << studies::annotatedConfig(rc.config);
    else std::cout << rc.json.dump(2) << "\n";
    return kExitOk;
  } catch (const studies::ConfigError& e) {
    std::fprintf(stderr, "silodem: %s\n", e.what());
    return kExitBadInput;
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "silodem: config error: the study or preset name is not UTF-8 text: %s\n", e.what());
    return kExitBadInput;
  }
}

int configReferenceCommand() {
  std::cout << studies::configReferenceMarkdown();
  return kExitOk;
}

}  // namespace silodem::app
