#include "silodem/studies/lammps_deck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/lammps_pour.h"
#include "silodem/studies/pour.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/study.h"
#include "silodem/studies/wall_run.h"
#include "lammps_input_lines.h"

namespace silodem::studies {

namespace fs = std::filesystem;

namespace {

using lammps_lines::number;

std::string dataFileOf(int replica) { return "packing" + std::to_string(replica) + ".data"; }

// min(a, b) of two equal-style variables, which LAMMPS's formulas do not have.
std::string minOf(const std::string& a, const std::string& b) {
  return "(" + a + "<" + b + ")*" + a + "+(" + a + ">=" + b + ")*" + b;
}

}  // namespace

void checkLammpsExportable(const StudyConfig& cfg) {
  if (cfg.study == "tradeoff")
    throw ConfigError("study", "\"tradeoff\"", "pour, upward-sweep or downward-sweep",
                      "the tradeoff is a grid of small silodem runs, not a wall program LAMMPS could run");
  if (cfg.study == "pour")
    throw ConfigError("study", "\"pour\"", "upward-sweep or downward-sweep",
                      "the pour study has no wall program; the export hands LAMMPS the wall runs");
  if (cfg.model.contact.law != NormalLaw::Hooke)
    throw ConfigError("model.law", "\"hertz\"", "\"hooke\"",
                      "the deck writes gran/hooke/history; silodem's Hertz law is not checked against LAMMPS's");
}

LammpsRun lammpsRunPlan(const StudyConfig& cfg, double speed, const std::string& tag, int replica) {
  const Schedule plan = scheduleFor(cfg, speed);
  LammpsRun r;
  r.tag = tag;
  r.replica = replica;
  r.speed = speed;
  r.input = "in." + tag;
  r.data = dataFileOf(replica);
  r.dumpDir = "dumps/" + tag;
  r.log = "log." + tag + ".lammps";
  r.moveSteps = plan.moveSteps;
  r.seriesSteps = plan.seriesSteps;
  // silodem checks the kinetic energy every series interval from the stop and gives up once
  // relax_max_time has passed on its clock: after this many intervals.
  r.relaxChecks = relaxIntervalsAtMost(cfg, plan);
  for (size_t k = 0; k < plan.snapSteps.size(); ++k)
    r.moving.push_back({"moving-" + std::to_string(k + 1), plan.snapSteps[k]});
  r.beyondMove = plan.beyondMove;
  return r;
}

std::string lammpsDataText(const ParticleArrays& p, double cylinderRadius, double floorZ, const std::string& title,
                           double boxTop) {
  double zTop = floorZ;
  for (size_t i = 0; i < p.size(); ++i) zTop = std::max(zTop, p.pos[i].z + p.radius[i]);
  zTop = std::max(zTop, boxTop - 10);
  const double R = cylinderRadius + 1;
  std::string s = title + "\n\n" + std::to_string(p.size()) + " atoms\n2 atom types\n\n" + number(-R) + " " + number(R) +
                  " xlo xhi\n" + number(-R) + " " + number(R) + " ylo yhi\n" + number(floorZ - 1) + " " + number(zTop + 10) +
                  " zlo zhi\n\nAtoms # sphere\n\n";
  for (size_t i = 0; i < p.size(); ++i) {
    const double d = 2 * p.radius[i];
    const double density = p.mass[i] / (M_PI / 6 * d * d * d);
    s += std::to_string(p.id[i] + 1) + " " + (p.immobile[i] ? "2" : "1") + " " + number(d) + " " + number(density) + " " +
         number(p.pos[i].x) + " " + number(p.pos[i].y) + " " + number(p.pos[i].z) + "\n";
  }
  s += "\nVelocities\n\n";
  for (size_t i = 0; i < p.size(); ++i)
    s += std::to_string(p.id[i] + 1) + " " + number(p.vel[i].x) + " " + number(p.vel[i].y) + " " + number(p.vel[i].z) + " " +
         number(p.omega[i].x) + " " + number(p.omega[i].y) + " " + number(p.omega[i].z) + "\n";
  return s;
}

std::string lammpsRunInput(const StudyConfig& cfg, const LammpsRun& run, LammpsRunStart start) {
  const double dt = cfg.model.dt;
  const int64_t M = run.moveSteps, S = run.seriesSteps, end = run.lastStep();
  const bool preload = start == LammpsRunStart::DataPreloaded;
  std::string s;
  auto line = [&s](const std::string& l) { s += l + "\n"; };
  line("# silodem export: " + cfg.study + ", " + run.tag + " (replica " + std::to_string(run.replica) +
       "), v_s = " + number(run.speed) + " d/tau. Generated; see README and manifest.json.");
  s += lammps_lines::scene(cfg, run.data, start == LammpsRunStart::Restart, S);
  // The side wall: a cylinder region displaced by v_s dt min(step, M - 1), so that its
  // velocity in the forces of step n is v_s for n = 1 .. M - 1 and zero after, as silodem's
  // wall program gives at t_n = n dt < M dt. It is at rest (zw = 0) during the preload: the
  // formula replaces the zero after it (an equal-style variable may be redefined; the region
  // reads it each step).
  const int64_t C = std::max<int64_t>(0, M - 1);
  const std::string moving = "variable zw equal \"" + number(run.speed * dt) + "*(step>0)*((step<" + number(C) +
                             ")*step+(step>=" + number(C) + ")*" + number(C) + ")\"";
  if (preload) {
    const int64_t steps = std::max<int64_t>(1, std::llround(cfg.packing.settle_max_time / dt));
    line("# Preload: the springs of the packing's contacts are not in the data file; settle again, wall at rest.");
    line("fix preload all halt " + number(S) + " v_keg <= " + number(cfg.packing.settle_threshold) + " error continue");
    line("run " + number(steps));
    line("unfix preload");
    line("reset_timestep 0");
  }
  line(moving);
  // The next dump step after `step`: the next snapshot (moving ones, then the stop) or series
  // sample (every S steps while moving, then every S steps from the stop), whichever comes first.
  std::vector<int64_t> snaps;
  for (const auto& m : run.moving) snaps.push_back(m.second);
  snaps.push_back(M);
  std::string next;
  int64_t previous = 0;
  for (int64_t k : snaps) {
    next += "(step>=" + number(previous) + ")*(step<" + number(k) + ")*" + number(k) + "+";
    previous = k;
  }
  const int64_t beyond = end + S;
  next += "(step>=" + number(M) + ")*" + number(beyond);
  line("variable snapnext equal \"" + next + "\"");
  line("variable a equal (floor(step/" + number(S) + ")+1)*" + number(S));
  line("variable sernext equal \"(step<" + number(M) + ")*((v_a<=" + number(M) + ")*v_a+(v_a>" + number(M) + ")*" +
       number(M + S) + ")+(step>=" + number(M) + ")*(" + number(M) + "+(floor((step-" + number(M) + ")/" + number(S) + ")+1)*" +
       number(S) + ")\"");
  line("variable nxt equal \"" + minOf("v_snapnext", "v_sernext") + "\"");
  s += lammps_lines::dumps(run.dumpDir + "/grains.*.dump", run.dumpDir + "/pairs.*.dump");
  line("dump_modify grains every v_nxt first yes\ndump_modify pairs every v_nxt first yes");
  // silodem's relaxation checks: at the stop and every S steps after it, ending when the
  // kinetic energy per grain is at the threshold or below.
  line("variable settled equal \"(step>=" + number(M) + ")*(((step-" + number(M) + ")%" + number(S) + ")==0)*(v_keg<=" +
       number(cfg.sweep.relax_threshold) + ")\"");
  line("fix relaxed all halt " + number(std::gcd(M, S)) + " v_settled > 0.5 error continue");
  line("run " + number(end));
  return s;
}

nlohmann::json toJson(const LammpsManifest& m) {
  nlohmann::json j = {{"format", "silodem-lammps-export"},
                      {"version", m.version},
                      {"study", m.study},
                      {"preset", m.preset},
                      {"config", m.config},
                      {"preload", m.preload},
                      {"poured_by", m.pouredBy},
                      {"silodem_version", m.silodemVersion},
                      {"silodem_commit", m.silodemCommit},
                      {"packings", nlohmann::json::array()},
                      {"runs", nlohmann::json::array()}};
  for (const LammpsPacking& p : m.packings) {
    nlohmann::json e = {{"replica", p.replica}, {"seed", p.seed}, {"data", p.data}, {"n_mobile", p.nMobile},
                        {"n_base", p.nBase}};
    if (p.pour) e["pour"] = toJson(*p.pour);
    if (p.pouredByLammps()) {
      e["base_data"] = p.baseData;
      e["pour_input"] = p.pourInput;
      e["pour_log"] = p.pourLog;
      e["pour_dump_dir"] = p.pourDumpDir;
      e["pour_rate"] = p.pourRate;
    }
    j["packings"].push_back(e);
  }
  for (const LammpsRun& r : m.runs) {
    nlohmann::json moving = nlohmann::json::array();
    for (const auto& [label, step] : r.moving) moving.push_back({{"label", label}, {"step", step}});
    j["runs"].push_back({{"tag", r.tag},
                         {"replica", r.replica},
                         {"speed", r.speed},
                         {"input", r.input},
                         {"data", r.data},
                         {"dump_dir", r.dumpDir},
                         {"log", r.log},
                         {"move_steps", r.moveSteps},
                         {"series_steps", r.seriesSteps},
                         {"relax_checks", r.relaxChecks},
                         {"moving_snapshots", moving},
                         {"snapshot_distances_beyond_move", r.beyondMove}});
  }
  return j;
}

LammpsManifest lammpsManifestFromJson(const nlohmann::json& j) {
  LammpsManifest m;
  try {
    if (j.at("format") != "silodem-lammps-export")
      throw ResultFormatError("\"format\" is " + j.at("format").dump() + ", not \"silodem-lammps-export\"");
    m.version = j.at("version").get<int>();
    if (m.version != kLammpsManifestVersion)
      throw ResultFormatError("manifest version " + std::to_string(m.version) + "; this build reads version " +
                              std::to_string(kLammpsManifestVersion));
    m.study = j.at("study").get<std::string>();
    m.preset = j.at("preset").get<std::string>();
    m.config = j.at("config");
    m.preload = j.at("preload").get<bool>();
    // Absent in the manifests written before LAMMPS could pour: silodem poured those.
    m.pouredBy = j.value("poured_by", std::string("silodem"));
    if (m.pouredBy != "silodem" && m.pouredBy != "lammps")
      throw ResultFormatError("\"poured_by\" is " + j.at("poured_by").dump() + ", not \"silodem\" or \"lammps\"");
    m.silodemVersion = j.at("silodem_version").get<std::string>();
    m.silodemCommit = j.at("silodem_commit").get<std::string>();
    for (const nlohmann::json& e : j.at("packings")) {
      LammpsPacking p;
      p.replica = e.at("replica").get<int>();
      p.seed = e.at("seed").get<uint64_t>();
      p.data = e.at("data").get<std::string>();
      p.nMobile = e.at("n_mobile").get<int64_t>();
      p.nBase = e.at("n_base").get<int64_t>();
      if (e.contains("pour")) p.pour = pourInfoFromJson(e.at("pour"));
      if (m.pouredBy == "lammps") {
        p.baseData = e.at("base_data").get<std::string>();
        p.pourInput = e.at("pour_input").get<std::string>();
        p.pourLog = e.at("pour_log").get<std::string>();
        p.pourDumpDir = e.at("pour_dump_dir").get<std::string>();
        p.pourRate = e.at("pour_rate").get<double>();
        if (p.pourInput.empty())
          throw ResultFormatError("packing " + std::to_string(p.replica) + " has an empty \"pour_input\"");
      }
      m.packings.push_back(p);
    }
    for (const nlohmann::json& e : j.at("runs")) {
      LammpsRun r;
      r.tag = e.at("tag").get<std::string>();
      r.replica = e.at("replica").get<int>();
      r.speed = e.at("speed").get<double>();
      r.input = e.at("input").get<std::string>();
      r.data = e.at("data").get<std::string>();
      r.dumpDir = e.at("dump_dir").get<std::string>();
      r.log = e.at("log").get<std::string>();
      r.moveSteps = e.at("move_steps").get<int64_t>();
      r.seriesSteps = e.at("series_steps").get<int64_t>();
      r.relaxChecks = e.at("relax_checks").get<int64_t>();
      for (const nlohmann::json& s : e.at("moving_snapshots"))
        r.moving.push_back({s.at("label").get<std::string>(), s.at("step").get<int64_t>()});
      r.beyondMove = e.at("snapshot_distances_beyond_move").get<std::vector<double>>();
      if (r.moveSteps < 1 || r.seriesSteps < 1 || r.relaxChecks < 0 || r.replica < 0)
        throw ResultFormatError("run " + r.tag + " has step counts out of range");
      m.runs.push_back(r);
    }
  } catch (const nlohmann::json::exception& e) {
    throw ResultFormatError(std::string("incomplete manifest: ") + e.what());
  }
  return m;
}

namespace {

std::string readmeText(const LammpsManifest& m) {
  std::string runs, pours;
  for (const LammpsRun& r : m.runs) runs += " " + r.tag;
  for (const LammpsPacking& p : m.packings) pours += " pour" + std::to_string(p.replica);
  const bool lammpsPour = m.pouredBy == "lammps";
  std::string s = "A silodem " + m.study + " study (preset " + m.preset +
                  ") as LAMMPS input, written by `silodem export lammps`.\n\n";
  if (lammpsPour)
    s += "First pour every replica's packing (one job each; a run needs its replica's pour<k>.restart):\n\n"
         "    for r in" + pours + "; do mpirun -np 64 lmp -in in.$r -log log.$r.lammps; done\n\n";
  s += "Run every wall run from this folder, e.g. on 64 ranks (each run is independent: one job each on a cluster):\n\n"
       "    for r in" + runs + "; do mpirun -np 64 lmp -in in.$r -log log.$r.lammps; done\n\n"
       "Then measure them with silodem (the same measurements, result.json, figures and report as a silodem run):\n\n"
       "    silodem import lammps . --out RESULT_FOLDER\n\n"
       "Files:\n";
  if (lammpsPour)
    s += "- base<k>.data: replica k's rough base as silodem makes it (type 2, LAMMPS id = silodem id + 1).\n"
         "- in.pour<k>: pours the packing onto it (fix pour), settles it, writes pour<k>.restart (which keeps\n"
         "  the contacts' springs, unlike a data file) and dumps it into dumps/pour<k>/.\n";
  else
    s += "- packing<k>.data: replica k's packing poured by silodem (type 1 mobile, type 2 the fixed base;\n"
         "  LAMMPS id = silodem id + 1).\n";
  s += "- in.<tag>: one wall run: the model, the floor, the moving side wall, the relaxation, the dumps.\n"
       "- dumps/<tag>/grains.<step>.dump and pairs.<step>.dump: written by LAMMPS at every snapshot and\n"
       "  series step (step 0 is the start of the wall program).\n"
       "- manifest.json: which step is which snapshot, and the config; import reads it.\n\n"
       "The deck (see the comments in each input):\n"
       "- pair_style gran/hooke/history and wall/gran with the config's k_n, k_t, gamma_n, gamma_t, mu, mu_w.\n"
       "- The side wall is one wall/gran/region fix for the whole run: re-issuing a wall fix resets its\n"
       "  springs, which would release the stress the wall locks in when it stops.\n";
  if (m.preload)
    s += "- The packing's tangential springs cannot go into a data file, so it first settles again in LAMMPS\n"
         "  (wall at rest) to the pour's kinetic-energy threshold; step 0 is after that.\n";
  s += "- One `run` for move and relaxation, ended by `fix halt` at silodem's relaxation checks.\n";
  return s;
}

// The runs of every replica (packings[k].data is what they read) and the manifest and README.
void writeRunsAndManifest(const StudyConfig& cfg, LammpsManifest& m, const std::string& outDir,
                          LammpsRunStart start) {
  const size_t speeds = cfg.study == "pour" ? 0 : cfg.sweep.speeds.size();
  for (const LammpsPacking& pk : m.packings) {
    const StudyConfig kCfg = replicaConfig(cfg, pk.replica);
    for (size_t j = 0; j < speeds; ++j) {
      const std::string tag = replicaPrefix(pk.replica) + "run" + std::to_string(j);
      LammpsRun run = lammpsRunPlan(kCfg, cfg.sweep.speeds[j], tag, pk.replica);
      run.data = pk.data;
      fs::create_directories(outDir + "/" + run.dumpDir);
      writeFileAtomic(outDir + "/" + run.input, lammpsRunInput(kCfg, run, start));
      m.runs.push_back(run);
    }
  }
  writeFileAtomic(outDir + "/" + kLammpsManifestName, toJson(m).dump(1) + "\n");
  writeFileAtomic(outDir + "/README", readmeText(m));
}

LammpsManifest manifestHead(const StudyConfig& cfg, const LammpsExportOptions& options) {
  LammpsManifest m;
  m.study = cfg.study;
  m.preset = cfg.preset;
  m.config = toJson(cfg);
  m.preload = options.preload;
  m.silodemVersion = options.silodemVersion;
  m.silodemCommit = options.silodemCommit;
  return m;
}

}  // namespace

void exportLammps(const StudyConfig& cfg, const std::vector<EngineState>& packings,
                  const std::vector<std::optional<PourInfo>>& pours, const std::string& outDir,
                  const LammpsExportOptions& options) {
  checkLammpsExportable(cfg);
  LammpsManifest m = manifestHead(cfg, options);
  for (size_t k = 0; k < packings.size(); ++k) {
    const StudyConfig kCfg = replicaConfig(cfg, static_cast<int>(k));
    const ParticleArrays& p = packings[k].particles;
    LammpsPacking pk;
    pk.replica = static_cast<int>(k);
    pk.seed = kCfg.packing.seed;
    pk.data = dataFileOf(static_cast<int>(k));
    for (uint8_t im : p.immobile) (im ? pk.nBase : pk.nMobile) += 1;
    if (k < pours.size()) pk.pour = pours[k];
    writeFileAtomic(outDir + "/" + pk.data,
                    lammpsDataText(p, cfg.packing.radius, sceneFor(cfg).floorZ,
                                   "silodem packing, replica " + std::to_string(k) + ", seed " +
                                       std::to_string(pk.seed) + ": type 1 mobile, type 2 base"));
    m.packings.push_back(pk);
  }
  writeRunsAndManifest(cfg, m, outDir, options.preload ? LammpsRunStart::DataPreloaded : LammpsRunStart::Data);
}

void exportLammpsWithPour(const StudyConfig& cfg, const std::string& outDir, const LammpsExportOptions& options) {
  checkLammpsExportable(cfg);
  // Throws ConfigError before anything is written; the replicas differ only by their seeds.
  const LammpsPourPlan plan = lammpsPourPlan(cfg);
  LammpsManifest m = manifestHead(cfg, options);
  m.preload = false;
  m.pouredBy = "lammps";
  for (int k = 0; k < cfg.packing.replicas; ++k) {
    const StudyConfig kCfg = replicaConfig(cfg, k);
    const EngineState base = pourBase(kCfg);
    const std::string r = std::to_string(k);
    LammpsPacking pk;
    pk.replica = k;
    pk.seed = kCfg.packing.seed;
    pk.data = "pour" + r + ".restart";
    pk.baseData = "base" + r + ".data";
    pk.pourInput = "in.pour" + r;
    pk.pourLog = "log.pour" + r + ".lammps";
    pk.pourDumpDir = "dumps/pour" + r;
    pk.pourRate = plan.insertedRate;
    pk.nBase = static_cast<int64_t>(base.particles.size());
    pk.nMobile = kCfg.packing.n;
    // The box reaches the last allowed burst's region: fix pour places no grain outside it.
    writeFileAtomic(outDir + "/" + pk.baseData,
                    lammpsDataText(base.particles, cfg.packing.radius, sceneFor(cfg).floorZ,
                                   "silodem rough base, replica " + r + ", seed " + std::to_string(pk.seed) +
                                       ": type 2; LAMMPS pours the type 1 grains",
                                   plan.boxTop));
    fs::create_directories(outDir + "/" + pk.pourDumpDir);
    writeFileAtomic(outDir + "/" + pk.pourInput,
                    lammpsPourInput(kCfg, plan, k, pk.baseData, pk.data, pk.pourDumpDir));
    m.packings.push_back(pk);
  }
  writeRunsAndManifest(cfg, m, outDir, LammpsRunStart::Restart);
}

}  // namespace silodem::studies
