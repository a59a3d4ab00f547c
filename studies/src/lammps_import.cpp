#include "silodem/studies/lammps_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <regex>

#include <unistd.h>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/folder_lock.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/lammps_deck.h"
#include "silodem/studies/lammps_dump.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/strict_json.h"
#include "silodem/studies/wall_run.h"

namespace silodem::studies {

namespace fs = std::filesystem;

namespace {

// What a run's log says about the engine and the work it did.
struct LogFacts {
  std::string version;  // "LAMMPS (29 Sep 2021 - Update 2)"
  int ranks = 0;
  double loopSeconds = 0;
  int64_t particleSteps = 0;
  bool found = false;           // the log exists
  bool preloadSettled = false;  // the preload's fix halt fired
  // A pour's log (lammps_pour.h): its two marker lines and whether its settling's halt fired.
  int64_t inserted = -1, pouredStep = -1, endStep = -1;
  double endKineticEnergy = kNoValue;
  bool pourSettled = false;
};

LogFacts readLog(const std::string& path) {
  LogFacts f;
  std::ifstream in(path);
  if (!in) return f;
  f.found = true;
  std::string line;
  // "Loop time of 12.3 on 4 procs for 5000 steps with 3400 atoms"
  const std::regex loop(R"(^Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps with ([0-9]+) atoms)");
  const std::regex poured(R"(^silodem-pour: inserted ([0-9]+) of [0-9]+ grains by step ([0-9]+))");
  const std::regex ended(R"(^silodem-pour: ended at step ([0-9]+), kinetic energy per grain (\S+))");
  std::smatch m;
  while (std::getline(in, line)) {
    if (f.version.empty() && line.rfind("LAMMPS (", 0) == 0) f.version = line;
    if (line.find("Fix halt condition for fix-id preload met") != std::string::npos) f.preloadSettled = true;
    if (line.find("Fix halt condition for fix-id settle met") != std::string::npos) f.pourSettled = true;
    try {
      if (std::regex_search(line, m, poured)) {
        f.inserted = std::stoll(m[1]);
        f.pouredStep = std::stoll(m[2]);
      } else if (std::regex_search(line, m, ended)) {
        f.endStep = std::stoll(m[1]);
        f.endKineticEnergy = std::stod(m[2]);
      }
    } catch (const std::exception&) {
      // Out of range: left unread, and refused below as a pour that did not end.
    }
    if (std::regex_search(line, m, loop)) {
      try {
        f.loopSeconds += std::stod(m[1]);
        f.ranks = std::stoi(m[2]);
        f.particleSteps += std::stoll(m[3]) * std::stoll(m[4]);
      } catch (const std::exception&) {
        // A damaged line: provenance only, so it is skipped rather than refused.
      }
    }
  }
  return f;
}

// The steps of a run's grain dumps, and the folder's path for each.
std::map<int64_t, std::string> dumpSteps(const std::string& dir) {
  std::map<int64_t, std::string> steps;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return steps;
  const std::regex name(R"(^grains\.([0-9]+)\.dump$)");
  std::smatch m;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    if (!std::regex_match(file, m, name)) continue;
    if (m[1].length() > 15) throw LammpsImportError(it->path().string() + ": a step number out of range");
    steps.emplace(std::stoll(m[1]), it->path().string());
  }
  if (ec) throw LammpsImportError(dir + ": cannot be listed: " + ec.message());
  return steps;
}

double kineticEnergyPerMobile(const ParticleArrays& p) {
  double e = 0;
  int64_t n = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.immobile[i]) continue;
    e += 0.5 * p.mass[i] * norm2(p.vel[i]) + 0.5 / p.invInertia[i] * norm2(p.omega[i]);
    ++n;
  }
  return n ? e / static_cast<double>(n) : 0.0;
}

// One run's dumps, read step by step.
class RunDumps {
 public:
  RunDumps(const std::string& exportDir, const LammpsRun& run, int64_t grains, int64_t baseGrains)
      : dir_(exportDir + "/" + run.dumpDir), run_(run), grains_(grains), base_(baseGrains), steps_(dumpSteps(dir_)) {}

  const std::map<int64_t, std::string>& steps() const { return steps_; }

  std::string grainsPath(int64_t step) const { return dir_ + "/grains." + std::to_string(step) + ".dump"; }

  // The states of these steps are kept once read: the snapshots that are also series samples
  // (start, stop, the relaxed end) and the start, measured again as the packing.
  void keep(int64_t step) { keep_.insert(step); }
  void forget(int64_t step) {
    keep_.erase(step);
    held_.erase(step);
  }

  SnapshotState state(int64_t step) {
    if (auto it = held_.find(step); it != held_.end()) return it->second;
    SnapshotState s = read(step);
    if (keep_.count(step)) held_.emplace(step, s);
    return s;
  }

 private:
  // Every dump must hold the packing's grains: the ids and kinds of the first one read (the
  // start), whose base has the manifest's count.
  SnapshotState read(int64_t step) {
    const std::string gp = grainsPath(step), pp = dir_ + "/pairs." + std::to_string(step) + ".dump";
    std::error_code ec;
    if (!fs::exists(gp, ec) || !fs::exists(pp, ec))
      throw LammpsImportError((fs::exists(gp, ec) ? pp : gp) + ": missing: run " + run_.tag +
                              " has no dump of step " + std::to_string(step) + " (LAMMPS has not run " + run_.input +
                              ", or not to the end: see " + run_.log + ")");
    try {
      LammpsGrains g = readLammpsGrains(gp);
      const LammpsPairs pairs = readLammpsPairs(pp);
      if (g.step != step || pairs.step != step)
        throw LammpsImportError(gp + ": holds step " + std::to_string(g.step) + " (pairs: " +
                                std::to_string(pairs.step) + "), its name says " + std::to_string(step));
      if (static_cast<int64_t>(g.particles.size()) != grains_)
        throw LammpsImportError(gp + ": " + std::to_string(g.particles.size()) + " grains, the packing has " +
                                std::to_string(grains_) + " (grains lost?)");
      if (ids_.empty()) {
        ids_ = g.particles.id;
        kinds_ = g.particles.immobile;
        int64_t base = 0;
        for (uint8_t k : kinds_) base += k;
        if (base != base_)
          throw LammpsImportError(gp + ": " + std::to_string(base) + " base grains (type 2), the packing has " +
                                  std::to_string(base_));
      } else if (g.particles.id != ids_ || g.particles.immobile != kinds_) {
        throw LammpsImportError(gp + ": its grains (ids or types) are not those of the run's first dump");
      }
      SnapshotState s;
      s.contacts = lammpsContacts(g, pairs, pp);
      for (const ContactRecord& c : s.contacts) s.maxOverlap = std::max(s.maxOverlap, c.overlap);
      s.kineticEnergyPerParticle = kineticEnergyPerMobile(g.particles);
      s.particles = std::move(g.particles);
      return s;
    } catch (const LammpsDumpError& e) {
      throw LammpsImportError(e.what());
    }
  }

  std::string dir_;
  const LammpsRun& run_;
  int64_t grains_, base_;
  std::map<int64_t, std::string> steps_;
  std::set<int64_t> keep_;
  std::map<int64_t, SnapshotState> held_;
  std::vector<int64_t> ids_;
  std::vector<uint8_t> kinds_;
};

struct ImportedRun {
  WallRunResult run;
  RunSummary summary;
  std::optional<Snapshot> start;  // the replica's packing, as LAMMPS starts its first run from it
};

ImportedRun importRun(const StudyConfig& cfg, const LammpsRun& run, const std::string& exportDir,
                      const std::string& outDir, int64_t grains, int64_t baseGrains, bool measurePacking) {
  RunDumps dumps(exportDir, run, grains, baseGrains);
  const SceneConfig scene = sceneFor(cfg);
  const double dt = cfg.model.dt, v = run.speed;
  const int64_t M = run.moveSteps, S = run.seriesSteps;
  if (dumps.steps().empty() || dumps.steps().rbegin()->first < M)
    throw LammpsImportError(dumps.grainsPath(M) + ": missing: run " + run.tag + " has no dump of its stop (step " +
                            std::to_string(M) + "); LAMMPS has not run " + run.input + ", or not to the end (see " +
                            run.log + ")");
  auto wallDistance = [&](int64_t step) { return v * static_cast<double>(std::min(step, M)) * dt; };
  dumps.keep(0);
  dumps.keep(M);

  std::vector<Snapshot> snaps;
  std::vector<double> zInitial;
  auto snapshot = [&](const std::string& label, int64_t step) {
    const std::string rel = "snapshots/" + run.tag + "_" + label + ".csv";
    snaps.push_back(measureSnapshot(dumps.state(step), scene, label, step * dt, wallDistance(step), cfg, zInitial,
                                    outDir + "/" + rel, rel));
  };
  snapshot("start", 0);
  for (const Vec3& r : snaps[0].particles.pos) zInitial.push_back(r.z);
  ImportedRun out;
  if (measurePacking) {
    // The start again, as the replica's packing, with the CSV where a silodem run keeps it.
    const std::string rel = "snapshots/" + replicaPrefix(run.replica) + "packing.csv";
    out.start = measureSnapshot(dumps.state(0), scene, "packing", 0, 0, cfg, {}, outDir + "/" + rel, rel);
  }
  for (const auto& [label, step] : run.moving) snapshot(label, step);
  snapshot("stop", M);

  // The series on silodem's schedule (WallRun): the start, every S steps while moving, then the
  // relaxation's checks, at the stop and every S steps after it, ending at the first whose
  // kinetic energy is at the threshold or below, or after relaxChecks intervals.
  SeriesResult series;
  auto sample = [&](int64_t step, const char* phase) {
    const SnapshotState s = dumps.state(step);
    const SnapshotView view = makeSnapshotView(s.particles, s.contacts, scene);
    appendSeriesSample(series, step * dt, wallDistance(step), measureSeriesPoint(view, cfg, apparentMass(view).value),
                       s.kineticEnergyPerParticle, phase);
    return s.kineticEnergyPerParticle;
  };
  sample(0, "move");
  for (int64_t k = S; k <= M; k += S) sample(k, "move");
  int64_t relaxedStep = M;
  bool settled = snaps.back().measured.kineticEnergyPerParticle <= cfg.sweep.relax_threshold;
  for (int64_t m = 1; !settled && m <= run.relaxChecks; ++m) {
    if (relaxedStep != M) dumps.forget(relaxedStep);  // not the end after all
    relaxedStep = M + m * S;
    dumps.keep(relaxedStep);  // the relaxed snapshot, if this check ends the run
    settled = sample(relaxedStep, "relax") <= cfg.sweep.relax_threshold;
  }
  // A dump past the end is of an earlier attempt of this job, not of this run.
  if (dumps.steps().rbegin()->first > relaxedStep)
    throw LammpsImportError(dumps.steps().rbegin()->second + ": after the run's end at step " +
                            std::to_string(relaxedStep) + " (its relaxation " +
                            (settled ? "reached the threshold there" : "ran out of time there") +
                            "): a dump of an earlier attempt? Empty " + run.dumpDir + " and run " + run.input +
                            " again");
  snapshot("relaxed", relaxedStep);
  out.run = assembleWallRun(cfg, v, run.tag, M, (relaxedStep - M) * dt, settled, snaps, run.beyondMove,
                            std::move(series));
  out.summary = runSummary(out.run);
  return out;
}

// The pour record of a packing LAMMPS poured, from its log; absent without the log (as for a
// packing file made without one). Refused: a pour that placed fewer grains or did not settle.
std::optional<PourInfo> lammpsPourRecord(const LammpsPacking& pk, const StudyConfig& cfg, const std::string& exportDir) {
  const std::string path = exportDir + "/" + pk.pourLog;
  const LogFacts log = readLog(path);
  if (!log.found) return std::nullopt;
  if (log.inserted < 0 || log.endStep < 0)
    throw LammpsImportError(path + ": the pour did not end (no \"silodem-pour:\" lines): run " + pk.pourInput +
                            " to its end before the wall runs");
  if (log.inserted != pk.nMobile)
    throw LammpsImportError(path + ": the pour placed " + std::to_string(log.inserted) + " of " +
                            std::to_string(pk.nMobile) + " grains (the insertion region full?)");
  if (!log.pourSettled)
    throw LammpsImportError(path + ": the pour did not reach the kinetic-energy threshold within "
                            "packing.settle_max_time, so the runs did not start from a settled packing");
  PourInfo info;
  info.baseGrains = pk.nBase;
  info.pourTime = static_cast<double>(log.pouredStep) * cfg.model.dt;
  info.settleTime = static_cast<double>(log.endStep - log.pouredStep) * cfg.model.dt;
  info.kineticEnergy = log.endKineticEnergy;
  info.particleSteps = log.particleSteps;
  info.wallSeconds = log.loopSeconds;
  return info;
}

// The manifest must describe the study its config says: every replica's packing once, and for
// every replica and wall speed the run silodem's own schedule gives.
void checkManifest(const LammpsManifest& m, const StudyConfig& cfg, const std::string& path) {
  const size_t speeds = cfg.sweep.speeds.size();
  if (m.packings.size() != static_cast<size_t>(cfg.packing.replicas) ||
      m.runs.size() != m.packings.size() * speeds)
    throw LammpsImportError(path + ": lists " + std::to_string(m.packings.size()) + " packings and " +
                            std::to_string(m.runs.size()) + " runs; its config has " +
                            std::to_string(cfg.packing.replicas) + " replicas of " + std::to_string(speeds) +
                            " wall speeds");
  for (size_t k = 0; k < m.packings.size(); ++k) {
    const LammpsPacking& pk = m.packings[k];
    if (pk.replica != static_cast<int>(k) || pk.nMobile < 1 || pk.nBase < 0)
      throw LammpsImportError(path + ": packing " + std::to_string(k) + " is not replica " + std::to_string(k) +
                              " or has no grains");
    for (size_t j = 0; j < speeds; ++j) {
      const LammpsRun& r = m.runs[k * speeds + j];
      const LammpsRun want = lammpsRunPlan(replicaConfig(cfg, static_cast<int>(k)), cfg.sweep.speeds[j],
                                           replicaPrefix(static_cast<int>(k)) + "run" + std::to_string(j),
                                           static_cast<int>(k));
      if (r.tag != want.tag || r.replica != want.replica || r.speed != want.speed || r.moveSteps != want.moveSteps ||
          r.seriesSteps != want.seriesSteps || r.relaxChecks != want.relaxChecks || r.moving != want.moving ||
          r.dumpDir != want.dumpDir)
        throw LammpsImportError(path + ": run " + r.tag + " is not the run " + want.tag +
                                " that its config schedules (edited, or written by another version?)");
    }
  }
}

}  // namespace

nlohmann::json importLammps(const std::string& exportDir, const std::string& outDir, const Provenance& provenance) {
  const std::string manifestPath = exportDir + "/" + kLammpsManifestName;
  LammpsManifest m;
  {
    std::error_code ec;
    if (!fs::exists(manifestPath, ec))
      throw LammpsImportError(manifestPath + ": missing: " + exportDir +
                              " is not a folder written by `silodem export lammps`");
    try {
      m = lammpsManifestFromJson(parseStrictJson(readFile(manifestPath)));
    } catch (const ResultFormatError& e) {
      throw LammpsImportError(manifestPath + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {
      throw LammpsImportError(manifestPath + ": not valid JSON: " + e.what());
    } catch (const std::runtime_error& e) {  // unreadable: a folder, no permission
      throw LammpsImportError(manifestPath + ": " + e.what());
    }
  }
  const StudyConfig cfg = fromJson(m.config);
  validate(cfg);
  if (toJson(cfg) != m.config)
    throw LammpsImportError(manifestPath + ": its config reads differently in this build (exported by silodem " +
                            m.silodemVersion + ", commit " + m.silodemCommit + ")");
  if (m.packings.empty() || m.runs.empty())
    throw LammpsImportError(manifestPath + ": lists no packing or no run");
  checkManifest(m, cfg, manifestPath);

  // Nothing half-written: the import goes to a hidden folder beside outDir, renamed to it at
  // the end and removed if anything is refused on the way.
  std::error_code ec;
  if (fs::exists(outDir, ec) && !fs::is_empty(outDir, ec))
    throw LammpsImportError(outDir + ": exists and is not empty; import into a new folder");
  fs::path out = fs::absolute(outDir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();  // "res/"
  const fs::path parent = out.parent_path();
  // The folders the import creates above its own, removed again if it is refused.
  fs::path topCreated;
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) topCreated = p;
  const std::string work = (parent / ("." + out.filename().string() + ".importing-" + std::to_string(::getpid()))).string();
  auto cleanUp = [&] {
    fs::remove_all(work, ec);
    for (fs::path p = parent; !topCreated.empty() && p != topCreated.parent_path(); p = p.parent_path())
      if (!fs::remove(p, ec)) break;  // only folders left empty
  };
  StudyResult result;
  try {
    fs::create_directories(work + "/snapshots");
    const FolderLock lock(work);
    result.study = m.study;
    result.preset = m.preset;
    result.config = m.config;
    ProvenanceResult& prov = result.provenance;
    prov.version = provenance.version;
    prov.commit = provenance.commit;
    prov.buildType = provenance.buildType;
    prov.threads = 1;
    prov.startTime = isoNow();
    prov.engine = "LAMMPS";
    prov.pouredBy = m.pouredBy;
    prov.source = fs::absolute(exportDir).lexically_normal().string();
    result.replicas = static_cast<int>(m.packings.size());
    double seconds = 0;
    int64_t particleSteps = 0;
    for (const LammpsPacking& pk : m.packings) {
      const StudyConfig kCfg = replicaConfig(cfg, pk.replica);
      const std::optional<PourInfo> pour = pk.pouredByLammps() ? lammpsPourRecord(pk, kCfg, exportDir) : pk.pour;
      bool first = true;
      for (const LammpsRun& run : m.runs) {
        if (run.replica != pk.replica) continue;
        ImportedRun r = importRun(kCfg, run, exportDir, work, pk.nMobile + pk.nBase, pk.nBase, first);
        if (first) {
          result.packings.push_back(PackingResult{pk.replica, pk.seed,
                                                  fs::absolute(exportDir + "/" + pk.data).lexically_normal().string(),
                                                  pk.nMobile, pk.nBase, pour, r.start->measured});
          first = false;
        }
        result.runs.push_back(std::move(r.run));
        result.runReplica.push_back(pk.replica);
        result.summaries.push_back(r.summary);
        const LogFacts log = readLog(exportDir + "/" + run.log);
        if (m.preload && log.found && !log.preloadSettled)
          throw LammpsImportError(exportDir + "/" + run.log + ": the preload did not reach the kinetic-energy "
                                  "threshold within packing.settle_max_time, so run " + run.tag +
                                  " did not start from a settled packing");
        if (prov.engineVersion.empty()) prov.engineVersion = log.version;
        prov.ranks = std::max(prov.ranks, log.ranks);
        seconds += log.loopSeconds;
        particleSteps += log.particleSteps;
      }
      if (first) throw LammpsImportError(manifestPath + ": replica " + std::to_string(pk.replica) + " has no run");
    }
    if (prov.engineVersion.empty()) prov.engineVersion = "unknown (no LAMMPS log found)";
    summarize(result);
    result.complete = true;
    prov.endTime = isoNow();
    prov.wallSeconds = seconds;
    prov.particleSteps = particleSteps;
    prov.particleStepsPerSecond = seconds > 0 ? particleSteps / seconds : 0.0;
  } catch (...) {
    cleanUp();
    throw;
  }
  const nlohmann::json j = toJson(result);
  try {
    writeFileAtomic(work + "/result.json", j.dump(1) + "\n");
    if (fs::exists(out, ec)) fs::remove(out);  // empty, checked above
    fs::rename(work, out);
  } catch (...) {
    cleanUp();
    throw;
  }
  return j;
}

}  // namespace silodem::studies
