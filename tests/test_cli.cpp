// The silodem binary from outside: bad input gives exit code 2 and a message naming the field
// (and leaves nothing behind); a run stopped at any point (SIGKILL, SIGTERM, a crash right after
// any kind of checkpoint) and resumed ends with the same result.json and snapshot files as a
// run never stopped; damaged checkpoints are refused; a numerically wrong run exits with 3 and
// keeps its last good checkpoint.
//
// The runs use a small, soft variant of the tiny preset (150 grains, k_n = 2e4, dt = 1e-3), a
// few seconds each, so the whole file stays within a couple of minutes on a loaded machine.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/study.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace silodem;
using namespace silodem::studies;

namespace {

// ---- Running the binary ----------------------------------------------------------------------

struct Outcome {
  int code = -1;    // exit status, or 128 + signal when killed
  std::string err;  // stderr
  std::string out;  // stdout
};

class Process {
 public:
  Process(const std::vector<std::string>& args, const std::vector<std::string>& env, const fs::path& logs)
      : errPath_(logs.string() + ".err"), outPath_(logs.string() + ".out") {
    pid_ = ::fork();
    if (pid_ == 0) {
      for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
      const int eo = ::open(outPath_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int ee = ::open(errPath_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(eo, 1);
      ::dup2(ee, 2);
      std::vector<char*> argv{const_cast<char*>(SILODEM_BIN)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(SILODEM_BIN, argv.data());
      ::_exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool running() {
    if (done_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) finish(st);
    return !done_;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  Outcome wait(double timeoutSeconds = 600) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
    while (running()) {
      if (std::chrono::steady_clock::now() > end) {
        ADD_FAILURE() << "silodem did not finish within " << timeoutSeconds << " s";
        ::kill(pid_, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    Outcome o;
    o.code = code_;
    o.err = slurp(errPath_);
    o.out = slurp(outPath_);
    return o;
  }

 private:
  static std::string slurp(const std::string& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }
  void finish(int st) {
    done_ = true;
    code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  pid_t pid_ = -1;
  bool done_ = false;
  int code_ = -1;
  std::string errPath_, outPath_;
};

Outcome cli(const std::vector<std::string>& args, const fs::path& logs, const std::vector<std::string>& env = {}) {
  return Process(args, env, logs).wait();
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silodem-cli-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// ---- The small study every run here uses -----------------------------------------------------

const char* kStudy = "upward-sweep";
const char* kPreset = "tiny";

std::vector<std::string> smallSets() {
  return {"packing.n=150",     "packing.pour_rate=100",  "model.kn=20000", "model.kt=5714.285714285715",
          "model.dt=0.001",    "sweep.speeds=[0.25,0.5]", "sweep.relax_max_time=5",
          "progress_interval=0.01"};
}

std::vector<std::string> runArgs(const fs::path& out, double checkpointInterval, bool quiet = true,
                                 const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a{"run", kStudy, "--preset", kPreset, "--no-render", "--out", out.string()};
  std::vector<std::string> sets = smallSets();
  sets.push_back("checkpoint_interval=" + std::to_string(checkpointInterval));
  for (const std::string& s : extra) sets.push_back(s);
  for (const std::string& s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  if (quiet) a.push_back("--quiet");
  return a;
}

std::string phaseOf(const fs::path& checkpoint) {
  try {
    return loadCheckpointFile(checkpoint.string()).header["phase"]["tag"].get<std::string>();
  } catch (const std::exception&) {
    return "";
  }
}

// Everything a result holds but the moment and the place it was made, the cadence of
// checkpoints and how many replicas ran at once (neither may matter).
json comparable(const fs::path& dir) {
  json r = json::parse(readFile((dir / "result.json").string()));
  const json prov = r["provenance"];
  r.erase("provenance");
  r["provenance"] = {{"particle_steps", prov["particle_steps"]}, {"threads", prov["threads"]}};
  for (json& p : r["packings"]) {
    p.erase("file");
    p["pour"].erase("wall_seconds");
  }
  r["config"].erase("checkpoint_interval");
  r["config"].erase("replicas_at_once");
  return r;
}

void expectSameResult(const fs::path& reference, const fs::path& dir) {
  const json a = comparable(reference), b = comparable(dir);
  EXPECT_TRUE(b.value("complete", false)) << dir;
  if (a != b) {
    std::string paths;
    int k = 0;
    for (const json& op : json::diff(a, b))
      if (k++ < 8) paths += " " + op["path"].get<std::string>();
    ADD_FAILURE() << dir << "/result.json differs from the uninterrupted run at" << paths;
  }
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(reference / "snapshots")) files.insert(e.path().filename());
  std::set<std::string> other;
  for (const auto& e : fs::directory_iterator(dir / "snapshots")) other.insert(e.path().filename());
  EXPECT_EQ(files, other);
  for (const std::string& f : files)
    EXPECT_EQ(readFile((reference / "snapshots" / f).string()), readFile((dir / "snapshots" / f).string()))
        << "snapshot " << f << " differs";
  EXPECT_FALSE(fs::exists(dir / kCheckpointFileName)) << "a completed run keeps no checkpoint";
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> v;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename());
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

// ---- Bad input -------------------------------------------------------------------------------

struct BadSet {
  const char* name;
  std::vector<std::string> sets;
  const char* field;
};

void PrintTo(const BadSet& b, std::ostream* os) { *os << b.name; }

class CliBadInput : public ::testing::TestWithParam<BadSet> {};

TEST_P(CliBadInput, ExitsWith2NamingTheFieldAndWritesNothing) {
  const BadSet& b = GetParam();
  const fs::path dir = tempDir(std::string("bad-") + b.name);
  const fs::path out = dir / "out";
  std::vector<std::string> args = runArgs(out, 60);
  for (const std::string& s : b.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const Outcome o = cli(args, dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find(b.field), std::string::npos) << "message does not name " << b.field << ": " << o.err;
  EXPECT_NE(o.err.find("must be"), std::string::npos) << "message does not say what is allowed: " << o.err;
  EXPECT_FALSE(fs::exists(out)) << "a rejected config left an output folder";
  EXPECT_FALSE(fs::exists(dir / "packings"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, CliBadInput,
    ::testing::Values(BadSet{"unknown_key", {"packing.nn=3"}, "packing.nn"},
                      BadSet{"unknown_top_key", {"checkpoint_every=3"}, "checkpoint_every"},
                      BadSet{"wrong_type", {"packing.n=\"many\""}, "packing.n"},
                      BadSet{"wrong_type_float", {"packing.n=2.5"}, "packing.n"},
                      BadSet{"n_zero", {"packing.n=0"}, "packing.n"},
                      BadSet{"n_negative", {"packing.n=-5"}, "packing.n"},
                      BadSet{"radius_small", {"packing.radius=1"}, "packing.radius"},
                      // k_n = 2e4: dt above 2/omega_0 = 0.01 is unstable...
                      BadSet{"dt_unstable", {"model.dt=0.02"}, "model.dt"},
                      // ...and above t_c/10 = 1.58e-3 a contact lasts fewer than 10 steps.
                      BadSet{"dt_few_steps", {"model.dt=0.005"}, "model.dt"},
                      BadSet{"mu_negative", {"model.mu=-0.1"}, "model.mu"},
                      BadSet{"checkpoint_interval", {"checkpoint_interval=0"}, "checkpoint_interval"},
                      BadSet{"speed_sign", {"sweep.speeds=[-0.1]"}, "sweep.speeds[0]"}),
    [](const ::testing::TestParamInfo<BadSet>& i) { return std::string(i.param.name); });

TEST(CliBadInputOther, UnknownStudy) {
  const fs::path dir = tempDir("bad-study");
  const Outcome o = cli({"run", "no-such-study", "--out", (dir / "out").string()}, dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("study"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("upward-sweep"), std::string::npos) << "should list the known studies: " << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(CliBadInputOther, WrongTypeInConfigFile) {
  const fs::path dir = tempDir("bad-file");
  std::ofstream(dir / "c.json") << R"({"model": {"mu": "high"}})";
  std::vector<std::string> args = runArgs(dir / "out", 60);
  args.push_back("--config");
  args.push_back((dir / "c.json").string());
  const Outcome o = cli(args, dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("model.mu"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(CliBadInputOther, OutputFolderThatCannotBeWritten) {
  const fs::path dir = tempDir("bad-out");
  std::ofstream(dir / "a-file") << "x";
  const fs::path out = dir / "a-file" / "out";  // under a regular file: cannot be created, even by root
  const Outcome o = cli(runArgs(out, 60), dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--out"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(out.string()), std::string::npos) << o.err;
  fs::remove_all(dir);
}

// The cached packing a run would reuse: damaged, or made by another config.
TEST(CliBadInputOther, DamagedOrMismatchedPackingIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = tempDir("bad-packing");
  std::vector<std::string> sets = smallSets();
  sets.push_back("checkpoint_interval=60");
  const ResolvedConfig rc = resolveConfig(kStudy, kPreset, "", sets);
  const std::string packing = packingFile(rc.json, (dir / "packings").string());
  fs::create_directories(dir / "packings");

  EngineState s;
  s.particles.pos = {{0, 0, 1}};
  s.particles.vel = s.particles.omega = s.particles.force = s.particles.torque = {{0, 0, 0}};
  s.particles.radius = {0.5};
  s.particles.invMass = {1};
  s.particles.invInertia = {10};
  s.particles.immobile = {0};
  s.particles.mass = {1};
  s.particles.id = {0};
  json otherKey = {{"packing", rc.json["packing"]}, {"model", rc.json["model"]}};
  otherKey["packing"]["seed"] = 99;
  const std::string good = encodeState(s, {{"kind", "packing"}, {"config", otherKey}, {"pour", json::object()}});
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x04;
  struct Case {
    const char* name;
    std::string bytes;
    const char* says;
  };
  for (const Case& c : {Case{"junk", "not a packing", "not a valid silodem state file"},
                        Case{"truncated", good.substr(0, good.size() - 5), "not a valid silodem state file"},
                        Case{"flipped", flipped, "checksum"},
                        Case{"mismatched", good, "different config"}}) {
    SCOPED_TRACE(c.name);
    writeFileAtomic(packing, c.bytes);
    const Outcome o = cli(runArgs(dir / "out", 60), dir / "log");
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(packing), std::string::npos) << "message does not name the file: " << o.err;
    EXPECT_NE(o.err.find(c.says), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "the rejected run left an output folder";
  }
  fs::remove_all(dir);
}

// ---- Checkpoints and resume ------------------------------------------------------------------

TEST(CliResume, FolderWithoutCheckpointIsRefused) {
  const fs::path dir = tempDir("resume-none");
  Outcome o = cli({"resume", (dir / "missing").string()}, dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("missing"), std::string::npos) << o.err;
  fs::create_directories(dir / "empty");
  o = cli({"resume", (dir / "empty").string()}, dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find((dir / "empty" / kCheckpointFileName).string()), std::string::npos) << o.err;
  fs::remove_all(dir);
}

TEST(CliResume, DamagedCheckpointIsRefusedAndTheIntactOneResumes) {
  const fs::path dir = tempDir("resume-damaged");
  const fs::path out = dir / "out";
  // A run that dies right after its second checkpoint of the pour (particles and all); the
  // checkpoints come often enough that even a fast engine writes two during the short pour.
  Outcome o = cli(runArgs(out, 0.01), dir / "log", {"SILODEM_TEST_CRASH_AFTER_CHECKPOINT=pour:2"});
  ASSERT_EQ(o.code, 137) << o.err;
  const fs::path cp = out / kCheckpointFileName;
  ASSERT_EQ(phaseOf(cp), "pour");
  const std::string good = readFile(cp.string());
  const std::vector<std::string> before = entries(out);

  EngineState one;
  const std::string stateFile = encodeState(one, {{"kind", "packing"}});
  struct Case {
    std::string name, bytes, says;
  };
  std::vector<Case> cases{{"empty", "", "too short"},
                          {"junk", std::string(100, 'x'), "wrong magic"},
                          {"packing file", stateFile, "not a checkpoint"}};
  for (size_t cut : {good.size() - 1, good.size() - 8, good.size() / 2, size_t(30)})
    cases.push_back({"truncated to " + std::to_string(cut), good.substr(0, cut), "not a valid silodem checkpoint"});
  for (size_t at : {size_t(9), size_t(40), good.size() / 3, good.size() - 20, good.size() - 1}) {
    std::string b = good;
    b[at] ^= 0x01;
    cases.push_back({"bit flipped at " + std::to_string(at), b, "checksum"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    writeFileAtomic(cp.string(), c.bytes);
    o = cli({"resume", out.string(), "--quiet"}, dir / "log");
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(cp.string()), std::string::npos) << "message does not name the file: " << o.err;
    EXPECT_NE(o.err.find(c.says), std::string::npos) << o.err;
    EXPECT_EQ(entries(out), before) << "a refused resume changed the run folder";
  }
  writeFileAtomic(cp.string(), good);
  o = cli({"resume", out.string(), "--quiet"}, dir / "log");
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(json::parse(readFile((out / "result.json").string()))["complete"].get<bool>());
  // Resuming a finished run: nothing to resume.
  o = cli({"resume", out.string(), "--quiet"}, dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("complete"), std::string::npos) << o.err;
  // Nor may a new run write over it.
  o = cli(runArgs(out, 0.05), dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--out"), std::string::npos) << o.err;
  fs::remove_all(dir);
}

// One uninterrupted reference, then the same study stopped in every way and at every kind of
// point, each resumed to the end and compared with the reference bit for bit.
TEST(CliResume, InterruptedRunsEndExactlyAsTheUninterruptedOne) {
  const fs::path root = tempDir("resume-equal");
  // The reference checkpoints rarely, the others every 0.05 s: the cadence must not matter.
  const fs::path ref = root / "ref" / "out";
  fs::create_directories(ref.parent_path());
  Outcome o = cli(runArgs(ref, 1000, /*quiet=*/false), root / "ref" / "log");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("pour"), std::string::npos) << "progress lines expected on stderr: " << o.err;
  EXPECT_FALSE(fs::exists(ref / kCheckpointFileName));

  auto fresh = [&](const std::string& name) {
    const fs::path d = root / name;  // own packing cache: the pour is redone too
    fs::create_directories(d);
    return d / "out";
  };
  auto resumeToEnd = [&](const fs::path& out, const fs::path& log) {
    const Outcome r = cli({"resume", out.string(), "--quiet"}, log);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "--quiet resume printed on stderr";
  };

  // Crashes right after a checkpoint of each kind, with a checkpoint after every chunk so that
  // the K-th one of a phase is at a fixed step: deterministic points in every phase (move:12
  // and relax:30 are in the second wall run; between:3 is the one after the first).
  for (const char* at : {"start:1", "pour:2", "settle:3", "between:2", "move:2", "relax:2", "between:3", "move:12",
                         "relax:30"}) {
    SCOPED_TRACE(at);
    std::string name = at;
    name[name.find(':')] = '-';
    const fs::path out = fresh(name);
    o = cli(runArgs(out, 1e-6), out.parent_path() / "log", {std::string("SILODEM_TEST_CRASH_AFTER_CHECKPOINT=") + at});
    ASSERT_EQ(o.code, 137) << "the crash point was not reached: " << o.err;
    EXPECT_EQ(phaseOf(out / kCheckpointFileName), name.substr(0, name.find('-')));
    resumeToEnd(out, out.parent_path() / "log");
    expectSameResult(ref, out);
  }

  {
    SCOPED_TRACE("crashed twice");
    const fs::path out = fresh("twice");
    o = cli(runArgs(out, 1e-6), out.parent_path() / "log", {"SILODEM_TEST_CRASH_AFTER_CHECKPOINT=settle:1"});
    ASSERT_EQ(o.code, 137) << o.err;
    o = cli({"resume", out.string(), "--quiet"}, out.parent_path() / "log",
            {"SILODEM_TEST_CRASH_AFTER_CHECKPOINT=relax:3"});
    ASSERT_EQ(o.code, 137) << o.err;
    resumeToEnd(out, out.parent_path() / "log");
    expectSameResult(ref, out);
    EXPECT_EQ(json::parse(readFile((out / "result.json").string()))["provenance"]["resumes"], 2);
  }

  // SIGKILL at whatever moment the run is at once it has checkpointed in the wall runs.
  for (const char* when : {"settle", "move", "relax"}) {
    SCOPED_TRACE(std::string("SIGKILL during ") + when);
    const fs::path out = fresh(std::string("kill-") + when);
    Process p(runArgs(out, 0.01), {}, out.parent_path() / "log");
    while (p.running() && phaseOf(out / kCheckpointFileName) != when)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(p.running()) << "the run ended before it could be killed";
    p.signal(SIGKILL);
    ASSERT_EQ(p.wait().code, 128 + SIGKILL);
    resumeToEnd(out, out.parent_path() / "log");
    expectSameResult(ref, out);
  }

  // SIGTERM and SIGINT: a checkpoint, a clean exit with 128 + the signal, and a resumable folder.
  for (int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGINT");
    const fs::path out = fresh(sig == SIGTERM ? "term" : "int");
    Process p(runArgs(out, 1000), {}, out.parent_path() / "log");
    // The first checkpoint is the one at the start; stop it somewhere in the pour.
    while (p.running() && phaseOf(out / kCheckpointFileName) != "start")
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (sig == SIGTERM) {
      // One session per folder: a resume while the run is still going is refused.
      const Outcome r = cli({"resume", out.string(), "--quiet"}, out.parent_path() / "log-busy");
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_NE(r.err.find("another silodem process"), std::string::npos) << r.err;
    }
    // A moment into the pour: the whole tiny run takes under half a second.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(p.running()) << "the run ended before it could be stopped";
    p.signal(sig);
    const Outcome t = p.wait(120);
    EXPECT_EQ(t.code, 128 + sig) << t.err;
    EXPECT_NE(t.err.find("silodem resume"), std::string::npos) << t.err;
    const CheckpointData cp = loadCheckpointFile((out / kCheckpointFileName).string());
    const std::string phase = cp.header["phase"]["tag"];
    EXPECT_NE(phase, "start") << "the stop wrote no checkpoint of its own";
    if (phase != "between") EXPECT_GT(cp.state.particles.size(), 0u);
    resumeToEnd(out, out.parent_path() / "log");
    expectSameResult(ref, out);
  }
  if (!HasFailure()) fs::remove_all(root);
}

// Replicas resume like one packing: crashes after replica 0 is done, in replica 1's pour and
// between its wall runs, each resumed to the same result as the run never stopped.
namespace {

// In <root>/<at>/out: the small study with `sets`, checkpointing after every chunk, killed
// right after checkpoint `at`; resumed and killed again after `again` if that comes; resumed to
// the end. Returns the run folder.
fs::path crashedTwiceAndResumed(const fs::path& root, const std::vector<std::string>& sets, const std::string& at,
                                const std::string& again) {
  std::string name = at;
  name[name.find(':')] = '-';
  const fs::path out = root / name / "out";
  fs::create_directories(out.parent_path());
  [&] {
    Outcome o = cli(runArgs(out, 1e-6, true, sets), out.parent_path() / "log",
                    {"SILODEM_TEST_CRASH_AFTER_CHECKPOINT=" + at});
    ASSERT_EQ(o.code, 137) << "the crash point was not reached: " << o.err;
    o = cli({"resume", out.string(), "--quiet"}, out.parent_path() / "log", {"SILODEM_TEST_CRASH_AFTER_CHECKPOINT=" + again});
    if (o.code == 137) o = cli({"resume", out.string(), "--quiet"}, out.parent_path() / "log");
    EXPECT_EQ(o.code, 0) << o.err;
  }();
  return out;
}

}  // namespace

TEST(CliResume, ReplicasResumeToTheSameResult) {
  const fs::path root = tempDir("resume-replicas");
  // In a row (side by side is the next test's).
  const std::vector<std::string> two{"packing.replicas=2", "replicas_at_once=1"};
  const fs::path ref = root / "ref" / "out";
  fs::create_directories(ref.parent_path());
  Outcome o = cli(runArgs(ref, 1000, true, two), root / "ref" / "log");
  ASSERT_EQ(o.code, 0) << o.err;
  const json r = json::parse(readFile((ref / "result.json").string()));
  ASSERT_EQ(r["packings"].size(), 2u);
  ASSERT_EQ(r["summary"]["speeds"][0]["final_saturation_stress"]["count"], 2);
  // Checkpoints "between" phases: 1 after replica 0's packing, 2 and 3 after its two wall runs,
  // 4 after replica 1's packing, 5 after its first wall run.
  for (const char* at : {"between:3", "between:4", "between:5"}) {
    SCOPED_TRACE(at);
    // And once more inside the next phase of the resumed session.
    const fs::path out = crashedTwiceAndResumed(root, two, at, "settle:1");
    if (HasFatalFailure()) return;
    expectSameResult(ref, out);
  }
  if (!HasFailure()) fs::remove_all(root);
}

// Three replicas on two threads run in two lanes side by side, one thread each (lane 1 runs
// replicas 0 and 2, lane 2 replica 1, then hands its thread to lane 1). The result must be bit
// for bit that of the three in a row on both threads, snapshots included, also when the run
// is killed at any checkpoint of either lane, once or twice, or at any moment, and resumed.
TEST(CliSideBySide, ReplicasSideBySideEndAsInARowThroughCrashesAndResumes) {
  const fs::path root = tempDir("side-by-side");
  const std::vector<std::string> inARow{"packing.replicas=3", "threads=2", "replicas_at_once=1"};
  const std::vector<std::string> sideBySide{"packing.replicas=3", "threads=2"};
  const fs::path ref = root / "ref" / "out";
  fs::create_directories(ref.parent_path());
  Outcome o = cli(runArgs(ref, 1000, true, inARow), root / "ref" / "log");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_FALSE(json::parse(readFile((ref / "result.json").string()))["provenance"].contains("replicas_side_by_side"));

  const fs::path side = root / "side" / "out";
  fs::create_directories(side.parent_path());
  o = cli(runArgs(side, 1000, true, sideBySide), root / "side" / "log");
  ASSERT_EQ(o.code, 0) << o.err;
  const json r = json::parse(readFile((side / "result.json").string()));
  EXPECT_EQ(r["provenance"]["replicas_side_by_side"], 2);
  ASSERT_EQ(r["packings"].size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r["packings"][k]["replica"], k);
  expectSameResult(ref, side);
  EXPECT_EQ(entries(side), (std::vector<std::string>{"result.json", "snapshots"})) << "lane checkpoints left behind";

  // A checkpoint after every chunk; which lane writes the K-th one of a kind depends on the
  // threads' timing, and the result must not. "between" counts both lanes' (11 in all).
  for (const char* at : {"start:1", "pour:3", "settle:2", "between:2", "between:5", "move:3", "relax:4",
                         "between:9"}) {
    SCOPED_TRACE(at);
    // And once more inside a phase of the resumed session.
    const fs::path out = crashedTwiceAndResumed(root, sideBySide, at, "move:2");
    if (HasFatalFailure()) return;
    expectSameResult(ref, out);
    EXPECT_EQ(entries(out), (std::vector<std::string>{"result.json", "snapshots"}));
  }

  // SIGTERM: both lanes checkpoint and the run exits with 128 + SIGTERM; SIGKILL at whatever
  // moment the lanes are at once both have checkpointed. Each resume ends as the uninterrupted run.
  for (int sig : {SIGTERM, SIGKILL}) {
    SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGKILL");
    const fs::path out = root / (sig == SIGTERM ? "term" : "kill") / "out";
    fs::create_directories(out.parent_path());
    Process p(runArgs(out, sig == SIGTERM ? 1000 : 0.01, true, sideBySide), {}, out.parent_path() / "log");
    auto ready = [&] {
      return sig == SIGTERM ? fs::exists(out / "result.json")
                            : fs::exists(out / "checkpoint-lane1.state") && fs::exists(out / "checkpoint-lane2.state");
    };
    while (p.running() && !ready()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(p.running()) << "the run ended before it could be stopped";
    p.signal(sig);
    o = p.wait();
    ASSERT_EQ(o.code, 128 + sig) << o.err;
    EXPECT_TRUE(fs::exists(out / "checkpoint-lane1.state"));
    EXPECT_TRUE(fs::exists(out / "checkpoint-lane2.state"));
    o = cli({"resume", out.string(), "--quiet"}, out.parent_path() / "log");
    EXPECT_EQ(o.code, 0) << o.err;
    expectSameResult(ref, out);
  }
  if (!HasFailure()) fs::remove_all(root);
}

// A second study on the packing the first one poured takes it from the cache: its cost is
// its own wall runs, not the pour another study paid for (else its rate would count steps it
// never made), and the pour's record stays in packings[].pour.
TEST(CliCachedPacking, ARunOnACachedPackingCountsOnlyItsOwnParticleSteps) {
  const fs::path root = tempDir("cached-packing");
  for (const char* name : {"first", "second"}) {
    const Outcome o = cli(runArgs(root / name, 1000), root / "log");
    ASSERT_EQ(o.code, 0) << name << ": " << o.err;
  }
  const json a = json::parse(readFile((root / "first" / "result.json").string()));
  const json b = json::parse(readFile((root / "second" / "result.json").string()));
  const int64_t pour = a["packings"][0]["pour"]["particle_steps"].get<int64_t>();
  ASSERT_GT(pour, 0);
  EXPECT_EQ(b["packings"][0]["pour"], a["packings"][0]["pour"]) << "the cached pour's record";
  // Runs carry no cost of their own: the second study's is the first's less the pour.
  const int64_t runs = b["provenance"]["particle_steps"].get<int64_t>();
  EXPECT_GT(runs, 0);
  EXPECT_EQ(a["provenance"]["particle_steps"].get<int64_t>(), pour + runs);
  EXPECT_EQ(b["runs"], a["runs"]) << "the same packing gives the same wall runs";
  if (!HasFailure()) fs::remove_all(root);
}

// silodem compare on two finished results that differ in one config field.
TEST(CliCompare, TwoResultsGiveTheTableTheJsonAndTheFigures) {
  const fs::path root = tempDir("compare");
  for (const char* seed : {"1", "2"}) {
    const Outcome o = cli(runArgs(root / seed, 1000, true, {std::string("packing.seed=") + seed}), root / "log");
    ASSERT_EQ(o.code, 0) << o.err;
  }
  const Outcome o = cli({"compare", (root / "1").string(), (root / "2").string(), "--out", (root / "cmp").string()},
                        root / "log");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("packing.seed"), std::string::npos) << "the config difference is listed: " << o.out;
  const json c = json::parse(readFile((root / "cmp" / "compare.json").string()));
  EXPECT_EQ(c["study"], kStudy);
  EXPECT_EQ(c["config_differences"][0]["key"], "packing.seed");
  EXPECT_GT(c["numbers"].size(), 9u);
  for (const char* f : {"compare.html", "figures/compare-stress.png", "figures/compare-sweep-saturation.png"})
    EXPECT_TRUE(fs::exists(root / "cmp" / f)) << f;
  if (!HasFailure()) fs::remove_all(root);
}

// ---- Numerical failure -----------------------------------------------------------------------

TEST(CliNumerical, OverlapStopsWithExit3AndKeepsTheLastGoodCheckpoint) {
  const fs::path dir = tempDir("numerical");
  const fs::path out = dir / "out";
  // Impacts in the pour overlap ~0.01 d with this soft k_n: far above this bound.
  Outcome o = cli(runArgs(out, 0.05, true, {"model.max_overlap=0.002"}), dir / "log");
  EXPECT_EQ(o.code, 3) << o.err;
  for (const char* word : {"numerically wrong", "step", "particle", "overlap", "checkpoint"})
    EXPECT_NE(o.err.find(word), std::string::npos) << "diagnosis lacks '" << word << "': " << o.err;
  const fs::path cp = out / kCheckpointFileName;
  ASSERT_TRUE(fs::exists(cp));
  EXPECT_NO_THROW(loadCheckpointFile(cp.string()));
  EXPECT_FALSE(fs::exists(out / "result.json"));
  // The kept checkpoint is good: resuming it runs into the same failure, not a file error.
  o = cli({"resume", out.string(), "--quiet"}, dir / "log");
  EXPECT_EQ(o.code, 3) << o.err;
  fs::remove_all(dir);
}

// Replicas side by side: the lane that fails stops the other (which checkpoints), the study
// exits 3 with the failing replica's diagnosis, and a resume meets the same failure.
TEST(CliNumerical, ASideBySideReplicaThatFailsStopsTheStudyWithExit3) {
  const fs::path dir = tempDir("numerical-side");
  const fs::path out = dir / "out";
  Outcome o = cli(runArgs(out, 0.05, true, {"model.max_overlap=0.002", "packing.replicas=2", "threads=2"}),
                  dir / "log");
  EXPECT_EQ(o.code, 3) << o.err;
  for (const char* word : {"numerically wrong", "replica", "step", "particle", "overlap"})
    EXPECT_NE(o.err.find(word), std::string::npos) << "diagnosis lacks '" << word << "': " << o.err;
  EXPECT_TRUE(fs::exists(out / kCheckpointFileName));
  EXPECT_FALSE(fs::exists(out / "result.json"));
  for (const char* lane : {"checkpoint-lane1.state", "checkpoint-lane2.state"})
    if (fs::exists(out / lane)) EXPECT_NO_THROW(loadCheckpointFile((out / lane).string())) << lane;
  o = cli({"resume", out.string(), "--quiet"}, dir / "log");
  EXPECT_EQ(o.code, 3) << o.err;
  fs::remove_all(dir);
}

// ---- The tradeoff study ------------------------------------------------------------------------

namespace {

// A tiny tradeoff of one replica a setting with the k_n, settle, size and speed sweeps emptied;
// `extra` sets the rest.
std::vector<std::string> tradeoffArgs(const fs::path& out, const std::vector<std::string>& extra) {
  std::vector<std::string> a{"run", "tradeoff", "--preset", "tiny", "--no-render", "--quiet", "--out", out.string()};
  std::vector<std::string> sets{"tradeoff.kns=[]", "tradeoff.settle_thresholds=[]", "tradeoff.sizes=[]",
                                "tradeoff.speeds=[]", "tradeoff.replicas=1", "threads=1"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  for (const std::string& s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

}  // namespace

TEST(CliTradeoff, BadGridValueExitsWith2NamingTheField) {
  const fs::path dir = tempDir("tradeoff-bad");
  const Outcome o = cli({"run", "tradeoff", "--preset", "tiny", "--no-render", "--out", (dir / "out").string(),
                         "--set", "tradeoff.dts=[1e-4,0.01]"},
                        dir / "log");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("tradeoff.dts[1]"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("must be"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(CliTradeoff, SigtermBetweenRunsThenResumeCompletes) {
  const fs::path dir = tempDir("tradeoff-resume");
  const fs::path out = dir / "out";
  Process p(tradeoffArgs(out, {"tradeoff.skins=[0.3,0.6]", "tradeoff.noise_replicas=1"}), {}, dir / "log1");
  // Stop once the first setting is in the result (the pour is behind it).
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (p.running() && std::chrono::steady_clock::now() < end) {
    try {
      if (json::parse(readFile((out / "result.json").string())).at("runs").size() >= 1) break;
    } catch (const std::exception&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  p.signal(SIGTERM);
  const Outcome stopped = p.wait();
  ASSERT_EQ(stopped.code, 128 + SIGTERM) << stopped.err;
  EXPECT_NE(stopped.err.find("silodem resume"), std::string::npos) << stopped.err;
  EXPECT_FALSE(json::parse(readFile((out / "result.json").string())).at("complete"));

  const Outcome resumed = cli({"resume", out.string(), "--no-render", "--quiet"}, dir / "log2");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const json r = json::parse(readFile((out / "result.json").string()));
  EXPECT_TRUE(r.at("complete"));
  EXPECT_EQ(r.at("provenance").at("resumes"), 1);
  // base, dt 1e-4 (= base), dt 2e-4, skin 0.3 (= base), skin 0.6, one nudged replica
  EXPECT_EQ(r.at("runs").size(), 6u);
  // A second resume has nothing to do.
  const Outcome again = cli({"resume", out.string(), "--no-render", "--quiet"}, dir / "log3");
  EXPECT_EQ(again.code, 2) << again.err;
  fs::remove_all(dir);
}

TEST(CliTradeoff, SigtermDuringThePourLeavesAResumableResult) {
  const fs::path dir = tempDir("tradeoff-pour-stop");
  const fs::path out = dir / "out";
  Process p(tradeoffArgs(out, {"tradeoff.skins=[]", "tradeoff.dts=[]", "tradeoff.noise_replicas=0"}), {}, dir / "log1");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the pour of the base packing
  p.signal(SIGTERM);
  const Outcome stopped = p.wait();
  ASSERT_EQ(stopped.code, 128 + SIGTERM) << stopped.err;
  const json partial = json::parse(readFile((out / "result.json").string()));
  EXPECT_FALSE(partial.at("complete"));
  EXPECT_TRUE(partial.at("runs").empty());
  // The pour wrote the tradeoff's checkpoint, as a sweep's would: the resume pours again.
  EXPECT_TRUE(fs::exists(out / "checkpoint.state"));
  const Outcome resumed = cli({"resume", out.string(), "--no-render", "--quiet"}, dir / "log2");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_TRUE(json::parse(readFile((out / "result.json").string())).at("complete"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.state"));
  fs::remove_all(dir);
}

TEST(CliTradeoff, KilledAfterACheckpointResumesToTheSameNumbers) {
  const fs::path dir = tempDir("tradeoff-kill");
  const std::vector<std::string> grid{"tradeoff.skins=[]", "tradeoff.noise_replicas=0"};
  const Outcome whole = cli(tradeoffArgs(dir / "whole", grid), dir / "log0");
  ASSERT_EQ(whole.code, 0) << whole.err;
  // Killed right after the checkpoint that follows the base run (the first is the start's).
  const fs::path out = dir / "killed";
  const Outcome killed = cli(tradeoffArgs(out, grid), dir / "log1", {"SILODEM_TEST_CRASH_AFTER_CHECKPOINT=between:2"});
  ASSERT_EQ(killed.code, 137) << killed.err;
  const Outcome resumed = cli({"resume", out.string(), "--quiet"}, dir / "log2");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(out / "figures")) << "the run said --no-render; its resume renders nothing either";
  const json a = json::parse(readFile((dir / "whole" / "result.json").string()));
  const json b = json::parse(readFile((out / "result.json").string()));
  EXPECT_EQ(b.at("provenance").at("resumes"), 1);
  ASSERT_EQ(a.at("runs").size(), 3u);  // base, dt 1e-4 (= base), dt 2e-4
  ASSERT_EQ(b.at("runs").size(), a["runs"].size());
  for (size_t k = 0; k < a["runs"].size(); ++k) {
    EXPECT_EQ(b["runs"][k]["results"], a["runs"][k]["results"]) << a["runs"][k]["tag"];
    EXPECT_EQ(b["runs"][k]["errors"], a["runs"][k]["errors"]) << a["runs"][k]["tag"];
  }
  EXPECT_EQ(b.at("recommendations"), a.at("recommendations"));
  fs::remove_all(dir);
}
