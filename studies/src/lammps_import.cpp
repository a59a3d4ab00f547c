#include "silodem/studies/lammps_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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
};

LogFacts readLog(const std::string& path) {
  LogFacts f;
  std::ifstream in(path);
  if (!in) return f;
  std::string line;
  // "Loop time of 12.3 on 4 procs for 5000 steps with 3400 atoms"
  const std::regex loop(R"(^Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps with ([0-9]+) atoms)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (f.version.empty() && line.rfind("LAMMPS (", 0) == 0) f.version = line;
    if (std::regex_search(line, m, loop)) {
      f.loopSeconds += std::stod(m[1]);
      f.ranks = std::stoi(m[2]);
      f.particleSteps += std::stoll(m[3]) * std::stoll(m[4]);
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
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string file = e.path().filename().string();
    if (std::regex_match(file, m, name)) steps.emplace(std::stoll(m[1]), e.path().string());
  }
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
  RunDumps(const std::string& exportDir, const LammpsRun& run, int64_t grains)
      : dir_(exportDir + "/" + run.dumpDir), run_(run), grains_(grains), steps_(dumpSteps(dir_)) {}

  const std::map<int64_t, std::string>& steps() const { return steps_; }

  std::string grainsPath(int64_t step) const { return dir_ + "/grains." + std::to_string(step) + ".dump"; }

  SnapshotState state(int64_t step) const {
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

 private:
  std::string dir_;
  const LammpsRun& run_;
  int64_t grains_;
  std::map<int64_t, std::string> steps_;
};

struct ImportedRun {
  WallRunResult run;
  RunSummary summary;
  Snapshot start;  // the replica's packing, as LAMMPS starts the wall program from it
};

ImportedRun importRun(const StudyConfig& cfg, const LammpsRun& run, const std::string& exportDir,
                      const std::string& outDir, int64_t grains) {
  const RunDumps dumps(exportDir, run, grains);
  const SceneConfig scene = sceneFor(cfg);
  const double dt = cfg.model.dt, v = run.speed;
  const int64_t M = run.moveSteps, S = run.seriesSteps;
  if (dumps.steps().empty() || dumps.steps().rbegin()->first < M)
    throw LammpsImportError(dumps.grainsPath(M) + ": missing: run " + run.tag + " has no dump of its stop (step " +
                            std::to_string(M) + "); LAMMPS has not run " + run.input + ", or not to the end (see " +
                            run.log + ")");
  const int64_t relaxedStep = dumps.steps().rbegin()->first;
  if (relaxedStep > run.lastStep())
    throw LammpsImportError(dumps.grainsPath(relaxedStep) + ": step " + std::to_string(relaxedStep) +
                            " is beyond the run's last step " + std::to_string(run.lastStep()) +
                            " (a dump of another export?)");
  auto wallDistance = [&](int64_t step) { return v * static_cast<double>(std::min(step, M)) * dt; };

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
  {
    // The start again, as the replica's packing, with the CSV where a silodem run keeps it.
    const std::string prefix = run.replica == 0 ? "" : "replica" + std::to_string(run.replica) + "-";
    const std::string rel = "snapshots/" + prefix + "packing.csv";
    out.start = measureSnapshot(dumps.state(0), scene, "packing", 0, 0, cfg, {}, outDir + "/" + rel, rel);
  }
  for (const auto& [label, step] : run.moving) snapshot(label, step);
  snapshot("stop", M);

  // The series on silodem's schedule: the start, every S steps while moving, every S from the
  // stop while relaxing, to the last check.
  SeriesResult series;
  auto sample = [&](int64_t step, const char* phase) {
    const SnapshotState s = dumps.state(step);
    const SnapshotView view = makeSnapshotView(s.particles, s.contacts, scene);
    const SeriesPoint p = measureSeriesPoint(view, cfg, apparentMass(view).value);
    series.time.push_back(step * dt);
    series.wallDistance.push_back(wallDistance(step));
    series.apparentMass.push_back(p.apparentMass);
    series.saturationStress.push_back(p.saturation);
    series.height.push_back(p.z0);
    series.kineticEnergy.push_back(s.kineticEnergyPerParticle);
    series.phase.push_back(phase);
  };
  sample(0, "move");
  for (int64_t k = S; k <= M; k += S) sample(k, "move");
  for (int64_t k = M + S; k <= relaxedStep; k += S) sample(k, "relax");
  if (relaxedStep > M && (relaxedStep - M) % S != 0)
    throw LammpsImportError(dumps.grainsPath(relaxedStep) + ": the run ends at step " + std::to_string(relaxedStep) +
                            ", which is none of the relaxation's checks (every " + std::to_string(S) +
                            " steps from the stop at " + std::to_string(M) + ")");
  snapshot("relaxed", relaxedStep);
  const bool settled = snaps.back().measured.kineticEnergyPerParticle <= cfg.sweep.relax_threshold;
  if (!settled && relaxedStep < run.lastStep())
    throw LammpsImportError(dumps.grainsPath(relaxedStep) + ": run " + run.tag + " ends at step " +
                            std::to_string(relaxedStep) + ", above the kinetic-energy threshold and before the "
                            "relaxation's end (step " + std::to_string(run.lastStep()) +
                            "): LAMMPS stopped early (see " + run.log + ")");

  WallRunResult& w = out.run;
  w.label = speedLabel(v);
  w.tag = run.tag;
  w.wallVelocity = v;
  w.moveTime = M * dt;
  w.moveDistance = v * M * dt;
  w.relaxTime = (relaxedStep - M) * dt;
  w.relaxedToThreshold = settled;
  for (const Snapshot& s : snaps) w.snapshots.push_back(s.measured);
  w.snapshotDistancesBeyondMove = run.beyondMove;
  const Snapshot& stop = snaps[snaps.size() - 2];
  w.displacements = {measureDisplacement(snaps.front(), stop, "movement", cfg),
                     measureDisplacement(stop, snaps.back(), "relaxation", cfg)};
  w.series = std::move(series);
  out.summary = runSummary(w);
  return out;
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
    }
  }
  const StudyConfig cfg = fromJson(m.config);
  validate(cfg);
  if (toJson(cfg) != m.config)
    throw LammpsImportError(manifestPath + ": its config reads differently in this build (exported by silodem " +
                            m.silodemVersion + ", commit " + m.silodemCommit + ")");
  if (m.packings.empty() || m.runs.empty())
    throw LammpsImportError(manifestPath + ": lists no packing or no run");

  // Nothing half-written: the import goes to a hidden folder beside outDir, renamed to it at
  // the end and removed if anything is refused on the way.
  std::error_code ec;
  if (fs::exists(outDir, ec) && !fs::is_empty(outDir, ec))
    throw LammpsImportError(outDir + ": exists and is not empty; import into a new folder");
  const fs::path out = fs::absolute(outDir).lexically_normal();
  const fs::path parent = out.parent_path();
  const bool parentExisted = fs::exists(parent, ec);
  const std::string work = (parent / ("." + out.filename().string() + ".importing-" + std::to_string(::getpid()))).string();
  auto cleanUp = [&] {
    fs::remove_all(work, ec);
    if (!parentExisted) fs::remove(parent, ec);  // only if still empty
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
    prov.source = fs::absolute(exportDir).lexically_normal().string();
    result.replicas = static_cast<int>(m.packings.size());
    double seconds = 0;
    int64_t particleSteps = 0;
    for (const LammpsPacking& pk : m.packings) {
      const StudyConfig kCfg = replicaConfig(cfg, pk.replica);
      bool first = true;
      for (const LammpsRun& run : m.runs) {
        if (run.replica != pk.replica) continue;
        ImportedRun r = importRun(kCfg, run, exportDir, work, pk.nMobile + pk.nBase);
        if (first) {
          result.packings.push_back(PackingResult{pk.replica, pk.seed,
                                                  fs::absolute(exportDir + "/" + pk.data).lexically_normal().string(),
                                                  pk.nMobile, pk.nBase, pk.pour, r.start.measured});
          first = false;
        }
        result.runs.push_back(std::move(r.run));
        result.runReplica.push_back(pk.replica);
        result.summaries.push_back(r.summary);
        const LogFacts log = readLog(exportDir + "/" + run.log);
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
