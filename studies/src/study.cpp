#include "silodem/studies/study.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>


#include "silodem/studies/folder_lock.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/pour.h"
#include "silodem/studies/results/study_result.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/tradeoff.h"
#include "silodem/studies/wall_run.h"

namespace silodem::studies {

namespace fs = std::filesystem;

namespace {


// Only what shapes the packing decides whether a cached one can be reused.
// The replica count is not among it: replica k's packing is the one a study of seed + k pours.
nlohmann::json packingKey(const nlohmann::json& cfgJson) {
  nlohmann::json packing = cfgJson.at("packing");
  packing.erase("replicas");
  return {{"packing", packing}, {"model", cfgJson.at("model")}};
}


std::string hashHex(const std::string& s) {
  const uint64_t h = stateChecksum(s.data(), s.size());
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace

StudyConfig replicaConfig(const StudyConfig& cfg, int k) {
  StudyConfig c = cfg;
  c.packing.seed = cfg.packing.seed + static_cast<uint64_t>(k);
  return c;
}

std::string configHash(const nlohmann::json& cfgJson) { return hashHex(cfgJson.dump()); }

std::string packingFile(const nlohmann::json& cfgJson, const std::string& cacheDir) {
  return cacheDir + "/packing-" + hashHex(packingKey(cfgJson).dump()) + ".state";
}

nlohmann::json checkPackingFile(const std::string& path, const nlohmann::json& cfgJson) {
  if (!fs::exists(path)) return nullptr;
  nlohmann::json header;
  loadStateFile(path, header);  // throws StateFileError if damaged
  if (!header.is_object() || !header.contains("kind") || header["kind"] != "packing")
    throw StateFileError(path + ": not a packing file (its header says kind " +
                         (header.is_object() && header.contains("kind") ? header["kind"].dump() : "?") +
                         "); remove it");
  if (!header.contains("config") || header["config"] != packingKey(cfgJson))
    throw StateFileError(path + ": packing file was made by a different config (hash collision?); remove it");
  return header;
}

std::string ensurePacking(const StudyConfig& cfg, const nlohmann::json& cfgJson, const std::string& cacheDir,
                          const RunControl& control, std::optional<PourInfo>* pourInfo, Checkpointer* cp,
                          const PhaseResume* resume) {
  const nlohmann::json key = packingKey(cfgJson);
  fs::create_directories(cacheDir);
  const std::string path = packingFile(cfgJson, cacheDir);
  const nlohmann::json header = checkPackingFile(path, cfgJson);
  if (!header.is_null()) {
    if (pourInfo && header.contains("pour")) {
      try {
        *pourInfo = pourInfoFromJson(header["pour"]);
      } catch (const ResultFormatError& e) {
        throw StateFileError(path + ": the packing file's pour record is damaged: " + e.what() + "; remove it");
      }
    }
    return path;
  }
  const PourResult r = pourPacking(cfg, control, cp, resume);
  PourInfo pour;
  pour.baseGrains = r.baseGrains;
  pour.pourTime = r.pourTime;
  pour.settleTime = r.settleTime;
  pour.kineticEnergy = r.kineticEnergy;
  pour.particleSteps = r.particleSteps;
  pour.wallSeconds = r.wallSeconds;
  saveStateFile(path, r.state, {{"kind", "packing"}, {"config", key}, {"pour", toJson(pour)}});
  if (pourInfo) *pourInfo = pour;
  return path;
}

std::string checkpointPath(const std::string& outDir) { return outDir + "/" + kCheckpointFileName; }

ResolvedConfig checkpointConfig(const CheckpointData& cp, const std::string& source) {
  const nlohmann::json& st = cp.header.at("study");
  if (!st.contains("config") || !st["config"].is_object())
    throw StateFileError(source + ": not a valid silodem checkpoint: it holds no config");
  ResolvedConfig rc;
  rc.config = fromJson(st["config"]);
  validate(rc.config);
  rc.json = toJson(rc.config);
  if (rc.json != st["config"])
    throw StateFileError(source + ": the checkpoint's config reads differently in this build (written by another "
                         "version?); it cannot be resumed bit-identically");
  return rc;
}

namespace {

// Resumed files may have been half-written when the run was killed: their temp files go.
void removeTempFiles(const std::string& dir) {
  std::error_code ec;
  for (const fs::path& d : {fs::path(dir), fs::path(dir) / "snapshots"}) {
    if (!fs::is_directory(d, ec)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(d, ec))
      if (e.is_regular_file(ec) && e.path().filename().string().find(".tmp.") != std::string::npos)
        fs::remove(e.path(), ec);
  }
}

// One session of a study: fresh (`from` null) or continuing a checkpoint.
nlohmann::json execute(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& opt,
                       const CheckpointData* from) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::string cache = opt.packingCache.empty() ? opt.outDir : opt.packingCache;
  const int replicas = cfg.packing.replicas;
  const size_t speeds = cfg.study == "pour" ? 0 : cfg.sweep.speeds.size();  // wall runs per replica
  const std::string cpPath = checkpointPath(opt.outDir);

  // The study's position: replica by replica, stage "packing" until that replica's packing is
  // in the result, then "runs" with the index of its next wall run.
  StudyResult result;
  int replica = 0;
  std::string stage = "packing";
  size_t nextRun = 0;
  int64_t particleSteps = 0;
  double wallBefore = 0;
  int resumes = 0;
  PhaseResume phase;
  std::string resumeTag = "start";
  std::unique_ptr<FolderLock> lock;
  if (!from) {
    // A damaged cached packing is bad input: refuse it before anything is written.
    for (int k = 0; k < replicas; ++k) {
      const nlohmann::json kJson = toJson(replicaConfig(cfg, k));
      checkPackingFile(packingFile(kJson, cache), kJson);
    }
    fs::create_directories(opt.outDir + "/snapshots");
    lock = std::make_unique<FolderLock>(opt.outDir);
    result.study = cfg.study;
    result.preset = cfg.preset;
    result.config = cfgJson;
    result.provenance.version = opt.provenance.version;
    result.provenance.commit = opt.provenance.commit;
    result.provenance.buildType = opt.provenance.buildType;
    result.provenance.threads = cfg.threads;
    result.provenance.startTime = isoNow();
    result.replicas = replicas;
  } else {
    try {
      const nlohmann::json& st = from->header.at("study");
      result = studyResultFromJson(st.at("result"));
      stage = st.at("stage").get<std::string>();
      replica = st.at("replica").get<int>();
      nextRun = st.at("next_run").get<size_t>();
      particleSteps = st.at("particle_steps").get<int64_t>();
      wallBefore = readExactNumber(st.at("wall_seconds"));
      resumes = st.at("resumes").get<int>() + 1;
      resumeTag = from->header.at("phase").at("tag").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      throw StateFileError(cpPath + ": not a valid silodem checkpoint: the study progress is incomplete: " + e.what());
    } catch (const ResultFormatError& e) {
      throw StateFileError(cpPath + ": not a valid silodem checkpoint: its result: " + e.what());
    }
    if ((stage != "packing" && stage != "runs") || result.config != cfgJson || nextRun > speeds || replica < 0 ||
        replica >= replicas || result.replicas != replicas ||
        result.packings.size() != static_cast<size_t>(replica + (stage == "runs")) ||
        result.runs.size() != replica * speeds + nextRun)
      throw StateFileError(cpPath + ": not a valid silodem checkpoint: its study progress does not match its config");
    phase = {cpPath, from->header["phase"], from->state, from->kept};
    lock = std::make_unique<FolderLock>(opt.outDir);
    removeTempFiles(opt.outDir);
    fs::create_directories(opt.outDir + "/snapshots");
  }
  ProvenanceResult& prov = result.provenance;
  auto sessionSeconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  auto finishProvenance = [&] {
    const double s = wallBefore + sessionSeconds();
    prov.endTime = isoNow();
    prov.wallSeconds = s;
    prov.particleSteps = particleSteps;
    prov.particleStepsPerSecond = s > 0 ? particleSteps / s : 0.0;
    prov.resumes = resumes;
  };
  auto write = [&] { writeFileAtomic(opt.outDir + "/result.json", toJson(result).dump(1) + "\n"); };

  std::unique_ptr<Checkpointer> cp;
  auto setStudy = [&] {
    if (!cp) return;
    cp->study = {{"config", cfgJson},
                 {"packing_cache", fs::absolute(cache).string()},
                 {"app", opt.appData},
                 {"replica", replica},
                 {"stage", stage},
                 {"next_run", nextRun},
                 {"particle_steps", particleSteps},
                 {"resumes", resumes},
                 {"wall_seconds", exactNumber(wallBefore + sessionSeconds())},
                 {"result", toJson(result)}};
  };
  if (opt.checkpoints) {
    cp = std::make_unique<Checkpointer>(cpPath, cfg.checkpoint_interval, opt.control.stopRequested);
    cp->beforeWrite = [&](nlohmann::json& st) { st["wall_seconds"] = exactNumber(wallBefore + sessionSeconds()); };
    if (!from) {
      setStudy();
      cp->write({{"tag", "start"}});
    }
  }
  if (resumeTag != "start" && resumeTag != "between" && resumeTag != "pour" && resumeTag != "settle" &&
      resumeTag != "move" && resumeTag != "relax")
    throw StateFileError(cpPath + ": not a valid silodem checkpoint: unknown phase \"" + resumeTag + "\"");
  const PhaseResume* pourResume = (from && (resumeTag == "pour" || resumeTag == "settle")) ? &phase : nullptr;
  const PhaseResume* runResume = (from && (resumeTag == "move" || resumeTag == "relax")) ? &phase : nullptr;
  auto runTag = [&](int k, size_t j) { return replicaPrefix(k) + "run" + std::to_string(j); };
  if (runResume && (stage != "runs" || !phase.phase.contains("run") || phase.phase["run"] != runTag(replica, nextRun)))
    throw StateFileError(cpPath + ": not a valid silodem checkpoint: its wall run does not match its study progress");

  try {
    for (int k = replica; k < replicas; ++k) {
      const StudyConfig kCfg = replicaConfig(cfg, k);
      const nlohmann::json kJson = toJson(kCfg);
      const bool resumedHere = k == replica;  // the replica a pour/move/relax checkpoint belongs to
      // Progress lines name the replica when there are several.
      RunControl control = opt.control;
      if (replicas > 1 && control.progress)
        control.progress = [&opt, k, replicas](const Progress& p) {
          Progress q = p;
          q.phase = "r" + std::to_string(k + 1) + "/" + std::to_string(replicas) + " " + p.phase;
          opt.control.progress(q);
        };
      std::optional<PourInfo> pourInfo;
      // Whether this study pours replica k's packing, and so counts the pour's particle-steps
      // (a packing taken from the cache was paid for by another study; its cost stays in
      // packings[].pour). A resume from one of the pour's checkpoints continues this study's
      // own pour, even when the packing reached the cache before the kill.
      const bool poursPacking = (resumedHere && pourResume) || !fs::exists(packingFile(kJson, cache));
      setStudy();
      const std::string path =
          ensurePacking(kCfg, kJson, cache, control, &pourInfo, cp.get(), resumedHere ? pourResume : nullptr);
      nlohmann::json header;
      const EngineState packing = loadStateFile(path, header);
      if (stage == "packing") {
        if (pourInfo && poursPacking) particleSteps += pourInfo->particleSteps;
        Simulation sim(sceneFor(kCfg));
        sim.loadState(packing);
        int64_t base = 0;
        for (uint8_t im : packing.particles.immobile) base += im;
        const std::string csv = "snapshots/" + replicaPrefix(k) + "packing.csv";
        const Snapshot s = takeSnapshot(sim, "packing", 0, 0, kCfg, {}, opt.outDir + "/" + csv, csv);
        result.packings.push_back(PackingResult{k, kCfg.packing.seed, fs::absolute(path).string(),
                                                static_cast<int64_t>(packing.particles.size()) - base, base, pourInfo,
                                                s.measured});
        stage = "runs";
        nextRun = 0;
        if (speeds == 0) finishProvenance();
        summarize(result);
        write();
        setStudy();
        if (cp) cp->write({{"tag", "between"}});
      }
      const size_t resumedRun = nextRun;
      for (size_t j = nextRun; j < speeds; ++j) {
        setStudy();
        WallRunOutcome r = runWall(kCfg, packing, cfg.sweep.speeds[j], opt.outDir, runTag(k, j), control, cp.get(),
                                   resumedHere && j == resumedRun ? runResume : nullptr);
        particleSteps += r.particleSteps;
        result.runs.push_back(std::move(r.run));
        result.runReplica.push_back(k);
        result.summaries.push_back(r.summary);
        nextRun = j + 1;
        finishProvenance();
        summarize(result);
        write();
        setStudy();
        if (cp) cp->write({{"tag", "between"}});
      }
      if (k + 1 < replicas) {
        replica = k + 1;
        stage = "packing";
        nextRun = 0;
      }
    }
  } catch (const NumericalFailure& e) {
    std::string kept = "the checkpoint this session resumed from";
    if (!cp) kept = "no checkpoint (checkpoints are off)";
    else if (cp->written() > 0) kept = "the last good checkpoint (" + cp->lastDescription() + ")";
    throw NumericalFailure(std::string(e.what()) + "; kept " + kept + (cp ? " in " + cpPath : std::string()));
  }
  result.complete = true;
  finishProvenance();
  write();
  if (cp) {
    std::error_code ec;
    fs::remove(cpPath, ec);
  }
  return toJson(result);
}

}  // namespace

nlohmann::json runStudy(const StudyConfig& cfg, const StudyOptions& opt) {
  const nlohmann::json cfgJson = toJson(cfg);
  // A grid of small runs with a checkpoint of its own (tradeoff.h).
  if (cfg.study == "tradeoff") return toJson(runTradeoff(cfg, cfgJson, opt));
  return execute(cfg, cfgJson, opt, nullptr);
}

nlohmann::json resumeStudy(const CheckpointData& checkpoint, const StudyOptions& options) {
  const std::string cpPath = checkpointPath(options.outDir);
  const ResolvedConfig rc = checkpointConfig(checkpoint, cpPath);
  StudyOptions opt = options;
  if (opt.packingCache.empty()) {
    const nlohmann::json& st = checkpoint.header.at("study");
    if (!st.contains("packing_cache") || !st["packing_cache"].is_string())
      throw StateFileError(cpPath + ": not a valid silodem checkpoint: it names no packing cache");
    opt.packingCache = st["packing_cache"].get<std::string>();
  }
  if (rc.config.study == "tradeoff") return toJson(resumeTradeoff(rc.config, rc.json, checkpoint, opt));
  return execute(rc.config, rc.json, opt, &checkpoint);
}

}  // namespace silodem::studies
