// Every bad input refused: a table of hostile inputs to `run`, `resume`, `render` and `bench`
// (every config section, --config files, --out targets, damaged run folders, bench options),
// each run through the binary from outside. For each case: the exit code, a fragment of the
// message (the field or file it names), that it took well under a second (refused before any
// work), and that nothing was written: the case's folder, which is the working directory and
// holds the out folder and the packing cache beside it, is exactly as the setup left it.
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "silodem/studies/checkpoint.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/lammps_deck.h"
#include "silodem/studies/results/study_result.h"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;
using namespace silodem::studies;

namespace {

struct Case {
  std::string name;
  std::vector<std::string> args;  // "{dir}" stands for the case's folder
  int code;
  std::string fragment;           // must appear in stderr (or stdout, for CLI11's usage errors)
  std::function<void(const fs::path&)> setup = nullptr;
};

// ---- Fixtures: small hand-made files in the case's folder -------------------------------------

void put(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

json configOf(const std::string& study) { return toJson(presetConfig(study, "tiny")); }

// A checkpoint between two phases, as a run writes it: study progress and config, no state.
std::string checkpointBytes(const json& config) {
  CheckpointData d;
  d.header = {{"kind", "checkpoint"},
              {"format", 1},
              {"study",
               {{"config", config}, {"packing_cache", "/nonexistent/packings"}, {"app", {{"render", false}}},
                {"stage", "packing"}, {"next_run", 0}, {"particle_steps", 0}, {"resumes", 0},
                {"wall_seconds", exactNumber(0.0)}, {"result", {{"config", config}}}}},
              {"phase", {{"tag", "between"}}}};
  return encodeCheckpoint(d);
}

const char* kCsvHeader = "id,x,y,z,radius,immobile,z_initial\n";
const char* kCsvRows = "0,0.1,0.2,0.5,0.5,1,0.5\n1,0.3,-0.2,2.1,0.5,0,2.4\n2,-1,1,3.2,0.5,0,3.3\n";

// A finished upward-sweep folder as render reads it: result.json (3 grains) and its snapshot,
// written through the results' own writer.
json renderResult() {
  StudyResult r;
  r.study = "upward-sweep";
  r.preset = "tiny";
  r.config = configOf("upward-sweep");
  r.complete = true;
  PackingResult p;
  p.nMobile = 2;
  p.nBase = 1;
  p.snapshot.label = "packing";
  p.snapshot.particlesFile = "snapshots/packing.csv";
  r.packings = {p};
  WallRunResult run;
  run.label = "v_s=+0.1";
  SnapshotResult stop;
  stop.label = "stop";
  stop.particlesFile = "snapshots/run0_stop.csv";
  run.snapshots = {stop};
  r.runs = {run};
  r.runReplica = {0};
  r.summaries = {runSummary(run)};
  summarize(r);
  return toJson(r);
}

std::function<void(const fs::path&)> renderFolder(const std::string& resultText, const std::string& csv,
                                                  bool withSnapshots = true) {
  return [=](const fs::path& d) {
    put(d / "run" / "result.json", resultText);
    if (withSnapshots) {
      put(d / "run" / "snapshots" / "packing.csv", std::string(kCsvHeader) + kCsvRows);
      put(d / "run" / "snapshots" / "run0_stop.csv", csv);
    }
  };
}

std::function<void(const fs::path&)> goodRenderFolderWith(const std::function<void(const fs::path&)>& extra) {
  return [=](const fs::path& d) {
    renderFolder(renderResult().dump(1), std::string(kCsvHeader) + kCsvRows)(d);
    extra(d);
  };
}

// A finished upward-sweep folder with a checkpoint in it.
std::function<void(const fs::path&)> resumeFolder(const std::string& checkpoint, const std::string& result) {
  return [=](const fs::path& d) {
    fs::create_directories(d / "run");
    if (!result.empty()) put(d / "run" / "result.json", result);
    if (!checkpoint.empty()) put(d / "run" / "checkpoint.state", checkpoint);
  };
}

std::string finishedUpward() {
  return json({{"study", "upward-sweep"}, {"config", configOf("upward-sweep")}, {"complete", true}, {"runs", json::array()}}).dump();
}

// A lock on a folder held by this process for the case's duration, as a running silodem would.
int gHeldLock = -1;
std::function<void(const fs::path&)> lockedFolder(const std::function<void(const fs::path&)>& inner) {
  return [=](const fs::path& d) {
    inner(d);
    gHeldLock = ::open((d / "run").c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    ::flock(gHeldLock, LOCK_EX);
  };
}

// An export folder as `silodem export lammps` writes it for the tiny upward sweep (one run of
// 50,000 steps), with `config` as its config and the given dump files (path -> bytes).
std::function<void(const fs::path&)> exportFolder(const json& config, const std::map<std::string, std::string>& dumps) {
  return [=](const fs::path& d) {
    const StudyConfig cfg = presetConfig("upward-sweep", "tiny");
    LammpsManifest m;
    m.study = "upward-sweep";
    m.preset = "tiny";
    m.config = config;
    m.packings.push_back({0, 1, "packing0.data", 2, 1, std::nullopt});
    m.runs.push_back(lammpsRunPlan(cfg, 0.1, "run0", 0));
    put(d / "exp" / "manifest.json", toJson(m).dump(1));
    for (const auto& [path, bytes] : dumps) put(d / "exp" / path, bytes);
  };
}

// The same with its packing poured by LAMMPS, whose log (log.pour0.lammps) is `pourLog`.
std::function<void(const fs::path&)> exportFolderPouredByLammps(const std::string& pourLog) {
  return [=](const fs::path& d) {
    const StudyConfig cfg = presetConfig("upward-sweep", "tiny");
    LammpsManifest m;
    m.study = "upward-sweep";
    m.preset = "tiny";
    m.config = configOf("upward-sweep");
    m.preload = false;
    m.pouredBy = "lammps";
    LammpsPacking pk{0, 1, "pour0.restart", 2, 1, std::nullopt};
    pk.baseData = "base0.data";
    pk.pourInput = "in.pour0";
    pk.pourLog = "log.pour0.lammps";
    pk.pourDumpDir = "dumps/pour0";
    pk.pourRate = 14.4;
    m.packings.push_back(pk);
    m.runs.push_back(lammpsRunPlan(cfg, 0.1, "run0", 0));
    m.runs.back().data = pk.data;
    put(d / "exp" / "manifest.json", toJson(m).dump(1));
    put(d / "exp" / pk.pourLog, pourLog);
  };
}

// A grain dump of three atoms at step `step`, in the export's columns; `rows` replaces the body.
std::string grainDump(int step, const std::string& rows = "") {
  std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) +
                  "\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff mm\n-4 4\n-4 4\n-1 20\nITEM: ATOMS id type radius mass "
                  "x y z vx vy vz omegax omegay omegaz f_side[1] f_side[2] f_side[3] f_side[4] f_side[5] f_side[6] "
                  "f_side[7] f_floor[1] f_floor[2] f_floor[3] f_floor[4] f_floor[5] f_floor[6] f_floor[7]\n";
  if (!rows.empty()) return s + rows;
  for (int id = 1; id <= 3; ++id)
    s += std::to_string(id) + (id == 1 ? " 2" : " 1") + " 0.5 1 0 0 " + std::to_string(0.5 + id) +
         " 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
  return s;
}

// ---- The table --------------------------------------------------------------------------------

std::vector<std::string> runArgs(const std::vector<std::string>& sets, const std::string& study = "upward-sweep") {
  std::vector<std::string> a{"run", study, "--preset", "tiny", "--no-render", "--quiet", "--out", "out"};
  for (const std::string& s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

Case set(const std::string& name, const std::string& assignment, const std::string& fragment,
         const std::string& study = "upward-sweep") {
  return {name, runArgs({assignment}, study), 2, fragment};
}

Case file(const std::string& name, const std::string& text, const std::string& fragment) {
  return {name, {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--config", "{dir}/cfg.json", "--out", "out"}, 2,
          fragment, [=](const fs::path& d) { put(d / "cfg.json", text); }};
}

// Values of one field refused in an upward sweep, the field named in the message.
struct FieldValues {
  std::string field;
  std::vector<std::string> values;  // as --set writes them
};

const std::vector<FieldValues> kRefusedValues = {
    {"model.kn", {"0", "-1", "1e308", "stiff"}},
    {"model.kt", {"-1", "1e308", "1e9"}},
    {"model.gamma_n", {"-1", "1e6"}},
    {"model.gamma_t", {"-1"}},
    {"model.mu", {"-0.1", "101"}},
    {"model.mu_wall", {"-1"}},
    {"model.d_ref", {"0"}},
    {"model.skin", {"0", "3"}},
    {"model.max_overlap", {"0", "0.6"}},
    {"model.dt", {"0", "-1e-4", "0.01", "null", "1e-300"}},
    {"model.law", {"cubic"}},
    {"model.foo", {"1"}},
    {"model", {"5"}},
    {"packing.n", {"0", "-1", "2.5"}},
    {"packing.radius", {"2", "1e6"}},
    {"packing.base_height", {"0.5"}},
    {"packing.seed", {"-1", "1.5"}},
    {"packing.pour_rate", {"0", "1e-300"}},
    {"packing.insert_gap", {"-1"}},
    {"packing.insert_height", {"0", "1e9"}},
    {"packing.release_speed", {"-1"}},
    {"packing.settle_threshold", {"0"}},
    {"packing.settle_max_time", {"0", "1e12"}},
    {"packing.nn", {"3"}},
    {"measure.slab_thickness", {"0", "1e-12"}},
    {"measure.series_interval", {"0", "1e-9"}},
    {"measure.zeta_bins", {"1", "1e6"}},
    {"measure.dz_min_z", {"-1"}},
    {"measure.dz_top_exclude", {"-1"}},
    {"measure.dz_bin", {"0", "1e-300"}},
    {"measure.map_dr", {"0", "1e-300"}},
    {"measure.map_dz", {"-1", "1e-8"}},
    {"measure.fit_top_exclude", {"-1"}},
    {"measure.fit_base_exclude", {"-1"}},
    {"measure.cg_width", {"-1"}},
    {"measure.cg_spacing", {"0", "2"}},
    {"sweep.speeds", {"[]", "0.1"}},
    {"sweep.move_distance", {"0", "1e15"}},
    {"sweep.move_time", {"-1", "1e308"}},
    {"sweep.relax_threshold", {"0"}},
    {"sweep.relax_max_time", {"0", "1e12"}},
    {"threads", {"0", "1000"}},
    {"checkpoint_interval", {"0"}},
    {"progress_interval", {"-1"}},
    {"study", {"downward-sweep"}},
    {"preset", {"paper"}},
    {"foo", {"1"}},
};

// A gtest name of letters, digits and underscores.
std::string caseName(const std::string& field, size_t k) {
  std::string n = field + "_" + std::to_string(k);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

std::vector<Case> cases() {
  const std::string longName(300, 'a');
  // Cases the field table below cannot say: the message's wording, several --set at once, a
  // field named by its index, other studies.
  std::vector<Case> c = {
      set("n_beyond_int", "packing.n=1e12", "between 1 and 10000000"),
      {"series_many", runArgs({"sweep.relax_max_time=1e5", "measure.series_interval=0.01"}), 2, "kMaxSeriesSamples"},
      {"map_cells", runArgs({"measure.map_dr=0.001", "measure.map_dz=0.01"}), 2, "kMaxMapCells"},
      {"cg_nodes", runArgs({"measure.cg_width=0.01", "measure.cg_spacing=0.005"}), 2, "kMaxMapCells"},
      set("speed_zero", "sweep.speeds=[0]", "sweep.speeds[0]"),
      set("speed_wrong_way", "sweep.speeds=[-0.1]", "sweep.speeds[0]"),
      set("speed_huge", "sweep.speeds=[11]", "sweep.speeds[0]"),
      set("speed_tiny", "sweep.speeds=[1e-17]", "sweep.speeds[0]"),
      set("speed_text", "sweep.speeds=[0.1,\"a\"]", "sweep.speeds[1]"),
      set("speed_down_wrong_way", "sweep.speeds=[0.1]", "sweep.speeds[0]", "downward-sweep"),
      {"move_distance_slow", runArgs({"sweep.speeds=[0.1,1e-5]", "sweep.move_distance=20"}), 2, "sweep.move_distance"},
      set("snapshot_negative", "sweep.snapshot_distances=[-1]", "sweep.snapshot_distances[0]"),
      set("snapshot_beyond_move", "sweep.snapshot_distances=[0.1,5]", "sweep.snapshot_distances[1]"),
      set("set_without_equals", "packing.n", "--set"),
      set("set_deep_value", "model.kn=" + std::string(100, '[') + std::string(100, ']'), "nesting deeper"),
      set("set_duplicate_key", "model={\"dt\": -1, \"dt\": 1e-4}", "duplicate key dt"),
      set("tradeoff_in_sweep", "tradeoff.n=5", "tradeoff"),
      {"study_unknown", {"run", "no-such-study", "--quiet", "--out", "out"}, 2, "study"},
      {"preset_unknown", {"run", "upward-sweep", "--preset", "nope", "--quiet", "--out", "out"}, 2, "preset"},
      set("pour_n_zero", "packing.n=0", "packing.n", "pour"),
      // tradeoff
      set("tradeoff_n_zero", "tradeoff.n=0", "tradeoff.n", "tradeoff"),
      set("tradeoff_radius_small", "tradeoff.radius=1", "tradeoff.radius", "tradeoff"),
      set("tradeoff_wall_speed_zero", "tradeoff.wall_speed=0", "tradeoff.wall_speed", "tradeoff"),
      set("tradeoff_dt_unstable", "tradeoff.dts=[1]", "tradeoff.dts[0]", "tradeoff"),
      set("tradeoff_replicas_zero", "tradeoff.replicas=0", "tradeoff.replicas", "tradeoff"),
      set("tradeoff_size_small", "tradeoff.sizes=[1]", "tradeoff.sizes[0]", "tradeoff"),
      set("tradeoff_move_huge", "tradeoff.move_distance=1e15", "tradeoff.move_distance", "tradeoff"),
      set("tradeoff_tolerance_huge", "tradeoff.tolerances=[2]", "tradeoff.tolerances[0]", "tradeoff"),
      // fields the tradeoff replaces by its own: refused, naming the one to set instead
      set("tradeoff_packing_n", "packing.n=5000", "its scene size is tradeoff.n", "tradeoff"),
      set("tradeoff_sweep_speeds", "sweep.speeds=[0.2]", "tradeoff.wall_speed", "tradeoff"),
      {"tradeoff_file_packing_radius",
       {"run", "tradeoff", "--preset", "tiny", "--quiet", "--config", "{dir}/cfg.json", "--out", "out"}, 2,
       "packing.radius = 6: not used by study tradeoff",
       [](const fs::path& d) { put(d / "cfg.json", "{\"packing\": {\"radius\": 6}}"); }},
      // --config files
      file("config_not_json", "{\"packing\": ", "--config"),
      file("config_array", "[1, 2]", "array"),
      file("config_empty", "", "--config"),
      file("config_deep", std::string(100000, '[') + std::string(100000, ']'), "nesting deeper"),
      file("config_duplicate_key", "{\"model\": {\"dt\": -1, \"dt\": 1e-4}}", "duplicate key model.dt"),
      file("config_duplicate_top", "{\"threads\": 1, \"threads\": 2}", "duplicate key threads"),
      file("config_other_study", "{\"study\": \"downward-sweep\"}", "study"),
      file("config_binary", std::string("\x01\xff\xfe{", 4), "--config"),
      file("config_bad_value", "{\"sweep\": {\"speeds\": [0.1, -1]}}", "sweep.speeds[1]"),
      {"config_directory", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--config", "{dir}", "--out", "out"}, 2,
       "directory"},
      {"config_missing", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--config", "{dir}/none.json", "--out", "out"}, 2,
       "--config"},
      {"config_fifo", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--config", "{dir}/fifo", "--out", "out"}, 2,
       "not a regular file", [](const fs::path& d) { ::mkfifo((d / "fifo").c_str(), 0644); }},
      // --out targets and the packing cache beside them
      {"out_proc", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "/proc/newdir"}, 2, "--out"},
      {"out_empty", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", ""}, 2, "--out"},
      {"out_long_name", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", longName}, 2, "--out"},
      {"out_is_file", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "f"}, 2, "not a folder",
       [](const fs::path& d) { put(d / "f", "x"); }},
      {"out_below_file", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "f/run"}, 2, "not a folder",
       [](const fs::path& d) { put(d / "f", "x"); }},
      {"packing_cache_is_file", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "out"}, 2, "packing cache",
       [](const fs::path& d) { put(d / "packings", "x"); }},
      {"out_has_result", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "run"}, 2, "result.json",
       resumeFolder("", finishedUpward())},
      {"out_has_checkpoint", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "run"}, 2, "silodem resume",
       resumeFolder(checkpointBytes(configOf("upward-sweep")), "")},
      {"out_in_use", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--out", "run"}, 2, "another silodem process",
       lockedFolder(resumeFolder(checkpointBytes(configOf("upward-sweep")), ""))},
      // the command line
      {"threads_option_zero", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--threads", "0", "--out", "out"}, 2,
       "--threads"},
      {"threads_option_negative", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--threads", "-1", "--out", "out"}, 2,
       "--threads"},
      {"threads_option_huge", {"run", "upward-sweep", "--preset", "tiny", "--quiet", "--threads", "1000", "--out", "out"}, 2,
       "--threads"},
      {"run_without_study", {"run"}, 2, "study"},
      {"unknown_option", {"run", "upward-sweep", "--bogus"}, 2, "--bogus"},
      {"show_unknown_study", {"show", "no-such-study"}, 2, "study"},
      // resume of damaged folders
      {"resume_missing", {"resume", "{dir}/none"}, 2, "no such run folder"},
      {"resume_long_name", {"resume", longName}, 2, "File name too long"},
      {"resume_no_checkpoint", {"resume", "run"}, 2, "no checkpoint", resumeFolder("", "")},
      {"resume_complete", {"resume", "run"}, 2, "complete", resumeFolder("", finishedUpward())},
      {"resume_checkpoint_directory", {"resume", "run"}, 2, "directory",
       [](const fs::path& d) { fs::create_directories(d / "run" / "checkpoint.state"); }},
      {"resume_checkpoint_fifo", {"resume", "run"}, 2, "not a regular file",
       [](const fs::path& d) {
         fs::create_directories(d / "run");
         ::mkfifo((d / "run" / "checkpoint.state").c_str(), 0644);
       }},
      {"resume_checkpoint_garbage", {"resume", "run"}, 2, "checkpoint.state", resumeFolder("not a checkpoint at all", "")},
      {"resume_checkpoint_truncated", {"resume", "run"}, 2, "checkpoint.state",
       resumeFolder(checkpointBytes(configOf("upward-sweep")).substr(0, 100), "")},
      {"resume_foreign_checkpoint", {"resume", "run"}, 2, "belongs to another run",
       resumeFolder(checkpointBytes(configOf("downward-sweep")), finishedUpward())},
      {"resume_other_config", {"resume", "run"}, 2, "config hash",
       resumeFolder(checkpointBytes([] {
                      json j = configOf("upward-sweep");
                      j["packing"]["n"] = 401;
                      return j;
                    }()),
                    finishedUpward())},
      {"resume_bad_config", {"resume", "run"}, 2, "model.dt",
       resumeFolder(checkpointBytes([] {
                      json j = configOf("upward-sweep");
                      j["model"]["dt"] = -1;
                      return j;
                    }()),
                    "")},
      {"resume_result_garbage", {"resume", "run"}, 2, "result.json",
       resumeFolder(checkpointBytes(configOf("upward-sweep")), "{\"study\": ")},
      {"resume_in_use", {"resume", "run"}, 2, "another silodem process",
       lockedFolder(resumeFolder(checkpointBytes(configOf("upward-sweep")), finishedUpward()))},
      // render of damaged folders
      {"render_missing", {"render", "{dir}/none"}, 2, "none"},
      {"render_no_result", {"render", "run"}, 2, "result.json", [](const fs::path& d) { fs::create_directories(d / "run"); }},
      {"render_result_empty_object", {"render", "run"}, 2, "study", renderFolder("{}", "")},
      {"render_runs_not_array", {"render", "run"}, 2, "runs", renderFolder([] {
         json r = renderResult();
         r["runs"] = 5;
         return r.dump();
       }(), std::string(kCsvHeader) + kCsvRows)},
      {"render_result_garbage", {"render", "run"}, 2, "result.json", renderFolder("{\"study\": [", "")},
      {"render_result_duplicate", {"render", "run"}, 2, "duplicate key study",
       renderFolder("{\"study\": \"upward-sweep\", \"study\": \"pour\"}", "")},
      {"render_no_snapshots", {"render", "run"}, 2, "packing.csv", renderFolder(renderResult().dump(), "", false)},
      {"render_tradeoff_old_schema", {"render", "run"}, 2, "result.json: not a silodem result this build reads: schema_version 1 is not the version 2",
       renderFolder(R"({"study": "tradeoff", "config": {}, "schema_version": 1, "runs": []})", "", false)},
      {"render_tradeoff_run_without_tag", {"render", "run"}, 2, "runs[0]",
       renderFolder(R"({"study": "tradeoff", "config": {}, "schema_version": 2, "preset": "tiny", "complete": true,
                       "provenance": {"version": "v", "commit": "c", "build_type": "Release", "threads": 1,
                                      "start_time": "t"},
                       "machine": {"hardware_threads": 2, "threads": 1},
                       "base": {"n": 300, "radius": 3, "dt": 1e-4, "kn": 2e5, "gamma_n": 50, "skin": 0.3,
                                "wall_speed": 0.1, "move_distance": 0.2, "settle_threshold": 1e-6,
                                "relax_max_time": 5, "replicas": 1, "seed": 1},
                       "quantities": [], "packings": [], "runs": [{"sweep": "dt"}]})",
                    "", false)},
      {"render_csv_garbage", {"render", "run"}, 2, "run0_stop.csv", renderFolder(renderResult().dump(), "garbage\x01\x02")},
      {"render_csv_nan", {"render", "run"}, 2, "run0_stop.csv",
       renderFolder(renderResult().dump(), std::string(kCsvHeader) + "0,0.1,0.2,0.5,0.5,1,0.5\n1,nan,-0.2,2.1,0.5,0,2.4\n2,-1,1,3.2,0.5,0,3.3\n")},
      {"render_csv_truncated_row", {"render", "run"}, 2, "run0_stop.csv",
       renderFolder(renderResult().dump(), std::string(kCsvHeader) + "0,0.1,0.2,0.5,0.5,1,0.5\n1,0.3,-0.2,2.1,0.5,0,2.4\n2,-1,1")},
      {"render_csv_missing_rows", {"render", "run"}, 2, "rows",
       renderFolder(renderResult().dump(), std::string(kCsvHeader) + "0,0.1,0.2,0.5,0.5,1,0.5\n")},
      {"render_csv_no_column", {"render", "run"}, 2, "radius", renderFolder(renderResult().dump(), "id,x,y,z\n0,1,2,3\n")},
      // compare of folders it cannot compare
      {"compare_one_folder", {"compare", "run"}, 2, "two or more", renderFolder(renderResult().dump(), "")},
      {"compare_missing", {"compare", "run", "none"}, 2, "none: no such result folder",
       renderFolder(renderResult().dump(), "")},
      {"compare_other_kind", {"compare", "run", "other"}, 2, "is a downward-sweep study",
       [](const fs::path& d) {
         renderFolder(renderResult().dump(), "")(d);
         json r = renderResult();
         r["study"] = "downward-sweep";
         put(d / "other" / "result.json", r.dump());
       }},
      {"compare_unfinished", {"compare", "run", "other"}, 2, "has not finished",
       [](const fs::path& d) {
         renderFolder(renderResult().dump(), "")(d);
         json r = renderResult();
         r["complete"] = false;
         put(d / "other" / "result.json", r.dump());
       }},
      {"compare_tradeoff", {"compare", "run", "other"}, 2, "a tradeoff result",
       [](const fs::path& d) {
         renderFolder(renderResult().dump(), "")(d);
         put(d / "other" / "result.json", json{{"study", "tradeoff"}, {"config", json::object()}}.dump());
       }},
      {"compare_old_schema", {"compare", "run", "other"}, 2, "schema_version 1",
       [](const fs::path& d) {
         renderFolder(renderResult().dump(), "")(d);
         json r = renderResult();
         r["schema_version"] = 1;
         put(d / "other" / "result.json", r.dump());
       }},
      {"render_figures_is_file", {"render", "run"}, 1, "figures",
       goodRenderFolderWith([](const fs::path& d) { put(d / "run" / "figures", "x"); })},
      {"render_in_use", {"render", "run"}, 2, "another silodem process",
       lockedFolder(goodRenderFolderWith([](const fs::path&) {}))},
      // export and import of LAMMPS decks
      {"export_tradeoff", {"export", "lammps", "tradeoff", "--preset", "tiny", "--out", "deck"}, 2, "tradeoff"},
      {"export_pour", {"export", "lammps", "pour", "--preset", "tiny", "--out", "deck"}, 2, "pour"},
      {"export_hertz", {"export", "lammps", "upward-sweep", "--preset", "tiny", "--set", "model.law=hertz", "--out", "deck"},
       2, "model.law"},
      {"export_bad_set", {"export", "lammps", "upward-sweep", "--preset", "tiny", "--set", "model.kn=0", "--out", "deck"},
       2, "model.kn"},
      {"export_no_out", {"export", "lammps", "upward-sweep", "--preset", "tiny"}, 2, "--out"},
      {"export_pour_no_preload",
       {"export", "lammps", "upward-sweep", "--preset", "tiny", "--lammps-pour", "--no-preload", "--out", "deck"}, 2,
       "--no-preload"},
      // 100 grains a tau at R = 5 d is 36 at R = 3 d: bursts of 51 grains, 0.54 of the insertion region.
      {"export_pour_rate_too_high",
       {"export", "lammps", "upward-sweep", "--preset", "tiny", "--lammps-pour", "--set", "packing.pour_rate=100",
        "--out", "deck"},
       2, "packing.pour_rate"},
      {"import_pour_unsettled", {"import", "lammps", "exp", "--out", "out"}, 2, "did not reach the kinetic-energy",
       exportFolderPouredByLammps("silodem-pour: inserted 2 of 2 grains by step 100\n"
                                  "silodem-pour: ended at step 200, kinetic energy per grain 0.5\n")},
      {"import_pour_unfinished", {"import", "lammps", "exp", "--out", "out"}, 2, "the pour did not end",
       exportFolderPouredByLammps("LAMMPS (29 Sep 2021 - Update 2)\n")},
      {"import_pour_short", {"import", "lammps", "exp", "--out", "out"}, 2, "placed 1 of 2 grains",
       exportFolderPouredByLammps("silodem-pour: inserted 1 of 2 grains by step 100\n"
                                  "silodem-pour: ended at step 200, kinetic energy per grain 0.5\n")},
      {"import_manifest_poured_by", {"import", "lammps", "exp", "--out", "out"}, 2, "poured_by",
       [](const fs::path& d) {
         exportFolderPouredByLammps("")(d);
         std::ifstream in(d / "exp" / "manifest.json");
         json m = json::parse(in);
         in.close();
         m["poured_by"] = "gromacs";
         put(d / "exp" / "manifest.json", m.dump());
       }},
      {"import_no_folder", {"import", "lammps", "{dir}/none", "--out", "out"}, 2, "manifest.json: missing"},
      {"import_manifest_garbage", {"import", "lammps", "exp", "--out", "out"}, 2, "manifest.json",
       [](const fs::path& d) { put(d / "exp" / "manifest.json", "{\"format\": "); }},
      {"import_manifest_other_format", {"import", "lammps", "exp", "--out", "out"}, 2, "format",
       [](const fs::path& d) { put(d / "exp" / "manifest.json", R"({"format": "other", "version": 1})"); }},
      {"import_manifest_bad_config", {"import", "lammps", "exp", "--out", "out"}, 2, "model.dt", exportFolder([] {
         json c = configOf("upward-sweep");
         c["model"]["dt"] = -1;
         return c;
       }(), {})},
      {"import_no_dumps", {"import", "lammps", "exp", "--out", "out"}, 2, "no dump of its stop",
       exportFolder(configOf("upward-sweep"), {})},
      {"import_dump_truncated", {"import", "lammps", "exp", "--out", "out"}, 2, "grains.0.dump:",
       exportFolder(configOf("upward-sweep"),
                    {{"dumps/run0/grains.0.dump", grainDump(0, "1 2 0.5 1 0 0 1.5\n")},
                     {"dumps/run0/pairs.0.dump", ""},
                     {"dumps/run0/grains.50000.dump", grainDump(50000)}})},
      {"import_dump_nan", {"import", "lammps", "exp", "--out", "out"}, 2, "not a finite number",
       exportFolder(configOf("upward-sweep"),
                    {{"dumps/run0/grains.0.dump",
                      grainDump(0, "1 2 0.5 1 0 0 1.5 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
                                   "2 1 0.5 1 nan 0 2.5 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
                                   "3 1 0.5 1 0 0 3.5 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n")},
                     {"dumps/run0/pairs.0.dump", ""},
                     {"dumps/run0/grains.50000.dump", grainDump(50000)}})},
      {"import_pairs_missing", {"import", "lammps", "exp", "--out", "out"}, 2, "pairs.0.dump: missing",
       exportFolder(configOf("upward-sweep"),
                    {{"dumps/run0/grains.0.dump", grainDump(0)}, {"dumps/run0/grains.50000.dump", grainDump(50000)}})},
      {"import_out_not_empty", {"import", "lammps", "exp", "--out", "out"}, 2, "not empty",
       [](const fs::path& d) {
         exportFolder(configOf("upward-sweep"), {{"dumps/run0/grains.0.dump", grainDump(0)}})(d);
         put(d / "out" / "notes.txt", "mine");
       }},
      // bench options
      {"bench_n_zero", {"bench", "--n", "0"}, 2, "--n"},
      {"bench_n_negative", {"bench", "--n", "-1"}, 2, "--n"},
      {"bench_n_huge", {"bench", "--n", "1000000000"}, 2, "--n"},
      {"bench_large_n_negative", {"bench", "--large-n", "-1"}, 2, "--large-n"},
      {"bench_steps_zero", {"bench", "--steps", "0"}, 2, "--steps"},
      {"bench_steps_negative", {"bench", "--steps", "-1"}, 2, "--steps"},
      {"bench_threads_zero", {"bench", "--threads", "0"}, 2, "--threads"},
      {"bench_threads_negative", {"bench", "--threads", "1", "-3"}, 2, "--threads"},
      {"bench_lammps_proc", {"bench", "--write-lammps", "/proc/x/y.data"}, 2, "--write-lammps"},
      {"bench_lammps_folder", {"bench", "--write-lammps", "{dir}"}, 2, "--write-lammps"},
      {"bench_variant_unknown", {"bench", "--variant", "nope"}, 2, "--variant"},
      {"bench_savings_steps_zero", {"bench", "--savings", "--steps", "0"}, 2, "--steps"},
  };
  for (const FieldValues& f : kRefusedValues)
    for (size_t k = 0; k < f.values.size(); ++k) c.push_back(set(caseName(f.field, k), f.field + "=" + f.values[k], f.field));
  return c;
}

// ---- Running one case -------------------------------------------------------------------------

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Everything under dir: path -> size and modification time (symlinks and FIFOs not followed).
// A folder's own time is left out: the write probe (create and remove a file) changes it.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); it.increment(ec)) {
    struct stat st {};
    ::lstat(it->path().c_str(), &st);
    out[fs::relative(it->path(), dir).string()] =
        S_ISDIR(st.st_mode) ? "folder"
                            : std::to_string(st.st_size) + "@" + std::to_string(st.st_mtim.tv_sec) + "." +
                                  std::to_string(st.st_mtim.tv_nsec);
  }
  return out;
}

class BadInput : public testing::TestWithParam<Case> {};

TEST_P(BadInput, RefusedWithItsFieldAndNothingWritten) {
  const Case& k = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("silodem-bad-" + k.name + "-" + std::to_string(::getpid()));
  const fs::path logs = fs::temp_directory_path() / ("silodem-bad-" + k.name + "-" + std::to_string(::getpid()) + ".log");
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (k.setup) k.setup(dir);
  const auto before = tree(dir);

  std::vector<std::string> args{SILODEM_BIN};
  for (std::string a : k.args) {
    for (size_t p; (p = a.find("{dir}")) != std::string::npos;) a.replace(p, 5, dir.string());
    args.push_back(a);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 1, (logs.string() + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, (logs.string() + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, SILODEM_BIN, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // A case that is not refused would start a run: stop it after 10 s rather than wait it out.
  int status = 0;
  bool killed = false;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(10) && !killed) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (gHeldLock >= 0) {
    ::close(gHeldLock);
    gHeldLock = -1;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const std::string err = slurp(logs.string() + ".err"), out = slurp(logs.string() + ".out");

  EXPECT_EQ(code, k.code) << "stderr: " << err << "\nstdout: " << out;
  EXPECT_NE((err + out).find(k.fragment), std::string::npos)
      << "no \"" << k.fragment << "\" in the message: " << err << out;
  // Refused before any work: the binary's start and one look at the input.
  EXPECT_LT(seconds, 1.0);
  EXPECT_EQ(tree(dir), before) << "the refused command wrote into " << dir;
  fs::remove_all(dir);
  fs::remove(logs.string() + ".err");
  fs::remove(logs.string() + ".out");
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<Case>& i) { return i.param.name; });

TEST(BadInputCorpus, HasAtLeastAHundredCases) { EXPECT_GE(cases().size(), 100u); }

}  // namespace
