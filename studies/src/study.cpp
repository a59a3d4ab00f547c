#include "silodem/studies/study.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>


#include "silodem/studies/folder_lock.h"
#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/pour.h"
#include "silodem/studies/results/study_result.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/thread_share.h"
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

int replicaLanes(const StudyConfig& cfg) {
  return std::max(1, std::min({cfg.replicas_at_once, cfg.packing.replicas, cfg.threads}));
}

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

// Where one lane is: it runs the replicas lane, lane + lanes, lane + 2 lanes, ... in order, each
// its packing stage ("packing" until the packing is in `part`) and then its wall runs ("runs",
// with the next run's index); "done" when it has no replica left. With one lane, `part` is the
// whole result and the lane's checkpoint is the study's.
struct Lane {
  int index = 0;
  int replica = 0;
  std::string stage = "packing";
  size_t nextRun = 0;
  int64_t particleSteps = 0;
  double wallSeconds = 0;  // the study's wall seconds when the lane's checkpoint was written
  StudyResult part;
  std::string resumeTag = "start";
  PhaseResume phase;
  std::unique_ptr<Checkpointer> cp;
};

std::string laneCheckpointPath(const std::string& outDir, int lane) {
  return outDir + "/checkpoint-lane" + std::to_string(lane + 1) + ".state";
}

// One session of a study: fresh (`from` null) or continuing a checkpoint. Its replicas run in
// replicaLanes(cfg) lanes side by side, each lane in a thread of its own when there are several.
class StudySession {
 public:
  StudySession(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& opt)
      : cfg_(cfg), cfgJson_(cfgJson), opt_(opt),
        cache_(opt.packingCache.empty() ? opt.outDir : opt.packingCache), replicas_(cfg.packing.replicas),
        speeds_(cfg.study == "pour" ? 0 : cfg.sweep.speeds.size()), lanes_(replicaLanes(cfg)),
        cpPath_(checkpointPath(opt.outDir)), share_(cfg.threads, lanes_), lane_(lanes_) {
    for (int l = 0; l < lanes_; ++l) {
      lane_[l].index = lane_[l].replica = l;
    }
  }

  nlohmann::json execute(const CheckpointData* from) {
    std::unique_ptr<FolderLock> lock;
    if (!from) {
      // A damaged cached packing is bad input: refuse it before anything is written.
      for (int k = 0; k < replicas_; ++k) {
        const nlohmann::json kJson = toJson(replicaConfig(cfg_, k));
        checkPackingFile(packingFile(kJson, cache_), kJson);
      }
      fs::create_directories(opt_.outDir + "/snapshots");
      lock = std::make_unique<FolderLock>(opt_.outDir);
      base_.study = cfg_.study;
      base_.preset = cfg_.preset;
      base_.config = cfgJson_;
      base_.provenance.version = opt_.provenance.version;
      base_.provenance.commit = opt_.provenance.commit;
      base_.provenance.buildType = opt_.provenance.buildType;
      base_.provenance.threads = cfg_.threads;
      base_.provenance.replicasSideBySide = lanes_;
      base_.provenance.startTime = isoNow();
      base_.replicas = replicas_;
      for (Lane& l : lane_) l.part = base_;
    } else {
      readStudy(*from);
      lock = std::make_unique<FolderLock>(opt_.outDir);
      removeTempFiles(opt_.outDir);
      fs::create_directories(opt_.outDir + "/snapshots");
    }
    if (opt_.checkpoints) {
      for (Lane& l : lane_) {
        l.cp = std::make_unique<Checkpointer>(lanes_ == 1 ? cpPath_ : laneCheckpointPath(opt_.outDir, l.index),
                                              cfg_.checkpoint_interval, [this] { return stopRequested(); });
        l.cp->beforeWrite = [this](nlohmann::json& st) { st["wall_seconds"] = exactNumber(studySeconds()); };
      }
      if (lanes_ == 1) {
        if (!from) {
          setStudy(lane_[0]);
          lane_[0].cp->write({{"tag", "start"}});
        }
      } else {
        // The study's own file, written at every session's start: what the lanes' files do not
        // hold (the config, where the packings are, the sessions so far). `resume` reads it first.
        Checkpointer top(cpPath_, cfg_.checkpoint_interval, {});
        top.study = {{"config", cfgJson_},   {"packing_cache", fs::absolute(cache_).string()},
                     {"app", opt_.appData},  {"lanes", lanes_},
                     {"resumes", resumes_},  {"wall_seconds", exactNumber(wallBefore_)},
                     {"result", toJson(base_)}};
        top.write({{"tag", "start"}});
      }
    }

    if (lanes_ == 1) {
      runLane(lane_[0]);
    } else {
      std::vector<std::thread> threads;
      for (Lane& l : lane_)
        threads.emplace_back([this, &l] {
          try {
            runLane(l);
          } catch (const StopRequested& e) {
            std::lock_guard<std::mutex> g(endMutex_);
            stops_ += std::string(stops_.empty() ? "" : "; ") + e.what();
          } catch (...) {
            std::lock_guard<std::mutex> g(endMutex_);
            if (!failure_) failure_ = std::current_exception();
            failed_ = true;  // the other lanes checkpoint and stop at their next chunk
          }
          share_.finished(l.index);
        });
      for (std::thread& t : threads) t.join();
      // The first failure, else (every unfinished lane stopped) one stop naming their checkpoints.
      if (failure_) std::rethrow_exception(failure_);
      if (!stops_.empty()) throw StopRequested(stops_);
    }

    StudyResult result = lanes_ == 1 ? std::move(lane_[0].part) : merged();
    result.complete = true;
    finishProvenance(result);
    summarize(result);
    writeResult(result);
    std::error_code ec;
    // The study's file first: without it nothing resumes, and a lane file left by a kill here
    // is only an orphan in a finished folder.
    fs::remove(cpPath_, ec);
    if (lanes_ > 1)
      for (int l = 0; l < lanes_; ++l) fs::remove(laneCheckpointPath(opt_.outDir, l), ec);
    return toJson(result);
  }

 private:
  bool stopRequested() const {
    return failed_.load() || (opt_.control.stopRequested && opt_.control.stopRequested());
  }
  double studySeconds() const {
    return wallBefore_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }
  int64_t particleSteps() const {
    int64_t n = 0;
    for (const Lane& l : lane_) n += l.particleSteps;
    return n;
  }
  // The replicas lane l runs.
  int laneReplicas(int l) const { return l < replicas_ ? (replicas_ - 1 - l) / lanes_ + 1 : 0; }

  void finishProvenance(StudyResult& r) const {
    ProvenanceResult& prov = r.provenance;
    const double s = studySeconds();
    prov.endTime = isoNow();
    prov.wallSeconds = s;
    prov.particleSteps = particleSteps();
    prov.particleStepsPerSecond = s > 0 ? prov.particleSteps / s : 0.0;
    prov.resumes = resumes_;
  }
  void writeResult(const StudyResult& r) const {
    writeFileAtomic(opt_.outDir + "/result.json", toJson(r).dump(1) + "\n");
  }

  // The lanes' parts as one result, replica by replica (the order of replicas in a row).
  StudyResult merged() const {
    StudyResult r = base_;
    for (int k = 0; k < replicas_; ++k) {
      const StudyResult& p = lane_[k % lanes_].part;
      for (const PackingResult& pk : p.packings)
        if (pk.replica == k) r.packings.push_back(pk);
      for (size_t i = 0; i < p.runs.size(); ++i)
        if (p.runReplica[i] == k) {
          r.runs.push_back(p.runs[i]);
          r.runReplica.push_back(k);
          r.summaries.push_back(p.summaries[i]);
        }
    }
    return r;
  }

  // After a lane's packing or wall run: result.json with all that is done. With one lane the
  // result lives in the lane (its checkpoint holds it whole, provenance included).
  void publish(Lane& lane) {
    std::lock_guard<std::mutex> g(resultMutex_);
    StudyResult all;
    StudyResult& r = lanes_ == 1 ? lane.part : (all = merged());
    if (!r.runs.empty() || speeds_ == 0) finishProvenance(r);
    summarize(r);
    writeResult(r);
  }

  void setStudy(Lane& lane) {
    if (!lane.cp) return;
    nlohmann::json st = {{"config", cfgJson_},
                         {"replica", lane.replica},
                         {"stage", lane.stage},
                         {"next_run", lane.nextRun},
                         {"particle_steps", lane.particleSteps},
                         {"wall_seconds", exactNumber(studySeconds())}};
    if (lanes_ == 1) {
      st["packing_cache"] = fs::absolute(cache_).string();
      st["app"] = opt_.appData;
      st["resumes"] = resumes_;
    } else {
      st["lane"] = lane.index;
      st["lanes"] = lanes_;
    }
    st["result"] = toJson(lane.part);  // only this lane's thread changes its part
    lane.cp->study = std::move(st);
  }

  void readStudy(const CheckpointData& from) {
    const nlohmann::json& st = from.header.at("study");
    int lanes = 1;
    try {
      if (st.contains("lanes")) lanes = st.at("lanes").get<int>();
      resumes_ = st.at("resumes").get<int>() + 1;
      wallBefore_ = readExactNumber(st.at("wall_seconds"));
    } catch (const nlohmann::json::exception& e) {
      throw StateFileError(cpPath_ + ": not a valid silodem checkpoint: the study progress is incomplete: " + e.what());
    }
    if (lanes != lanes_)
      throw StateFileError(cpPath_ + ": not a valid silodem checkpoint: it ran " + std::to_string(lanes) +
                           " replicas side by side, its config says " + std::to_string(lanes_));
    if (lanes_ == 1) {
      readLane(from, cpPath_, lane_[0]);
      base_ = lane_[0].part;
      return;
    }
    try {
      base_ = studyResultFromJson(st.at("result"));
    } catch (const nlohmann::json::exception& e) {
      throw StateFileError(cpPath_ + ": not a valid silodem checkpoint: the study progress is incomplete: " + e.what());
    } catch (const ResultFormatError& e) {
      throw StateFileError(cpPath_ + ": not a valid silodem checkpoint: its result: " + e.what());
    }
    if (base_.config != cfgJson_ || base_.replicas != replicas_ || !base_.packings.empty() || !base_.runs.empty())
      throw StateFileError(cpPath_ + ": not a valid silodem checkpoint: its study progress does not match its config");
    for (Lane& l : lane_) {
      const std::string path = laneCheckpointPath(opt_.outDir, l.index);
      l.part = base_;
      // A lane killed before its first checkpoint starts again from its first replica.
      if (!fs::exists(path)) continue;
      readLane(loadCheckpointFile(path), path, l);
      wallBefore_ = std::max(wallBefore_, l.wallSeconds);
    }
  }

  void readLane(const CheckpointData& d, const std::string& path, Lane& lane) {
    const nlohmann::json& st = d.header.at("study");
    try {
      lane.part = studyResultFromJson(st.at("result"));
      lane.stage = st.at("stage").get<std::string>();
      lane.replica = st.at("replica").get<int>();
      lane.nextRun = st.at("next_run").get<size_t>();
      lane.particleSteps = st.at("particle_steps").get<int64_t>();
      lane.wallSeconds = readExactNumber(st.at("wall_seconds"));
      lane.resumeTag = d.header.at("phase").at("tag").get<std::string>();
      if (lanes_ > 1 && (st.at("lane") != lane.index || st.at("lanes") != lanes_ || st.at("config") != cfgJson_))
        throw StateFileError(path + ": not a valid silodem checkpoint: it is not of lane " +
                             std::to_string(lane.index + 1) + " of this study");
    } catch (const nlohmann::json::exception& e) {
      throw StateFileError(path + ": not a valid silodem checkpoint: the study progress is incomplete: " + e.what());
    } catch (const ResultFormatError& e) {
      throw StateFileError(path + ": not a valid silodem checkpoint: its result: " + e.what());
    }
    const int step = lane.replica - lane.index;
    const int done = step >= 0 && step % lanes_ == 0 ? step / lanes_ : -1;  // the lane's replicas before this one
    const bool finished = lane.stage == "done";
    bool ok = (lane.stage == "packing" || lane.stage == "runs" || finished) && done >= 0 &&
              (finished ? done == laneReplicas(lane.index) && lanes_ > 1 && lane.nextRun == 0
                        : done < laneReplicas(lane.index)) &&
              lane.nextRun <= speeds_ && lane.part.config == cfgJson_ && lane.part.replicas == replicas_ &&
              lane.part.packings.size() == static_cast<size_t>(done + (lane.stage == "runs")) &&
              lane.part.runs.size() == static_cast<size_t>(done) * speeds_ + lane.nextRun;
    for (size_t i = 0; ok && i < lane.part.runs.size(); ++i)
      ok = speeds_ > 0 && lane.part.runReplica[i] == lane.index + lanes_ * static_cast<int>(i / speeds_);
    if (!ok)
      throw StateFileError(path + ": not a valid silodem checkpoint: its study progress does not match its config");
    const std::string& tag = lane.resumeTag;
    if (tag != "start" && tag != "between" && tag != "pour" && tag != "settle" && tag != "move" && tag != "relax")
      throw StateFileError(path + ": not a valid silodem checkpoint: unknown phase \"" + tag + "\"");
    lane.phase = {path, d.header["phase"], d.state, d.kept};
    if ((tag == "move" || tag == "relax") &&
        (lane.stage != "runs" || !lane.phase.phase.contains("run") ||
         lane.phase.phase["run"] != runTag(lane.replica, lane.nextRun)))
      throw StateFileError(path + ": not a valid silodem checkpoint: its wall run does not match its study progress");
  }

  static std::string runTag(int k, size_t j) { return replicaPrefix(k) + "run" + std::to_string(j); }

  void runLane(Lane& lane) {
    const bool resumed = lane.resumeTag != "start";
    const PhaseResume* pourResume = resumed && (lane.resumeTag == "pour" || lane.resumeTag == "settle") ? &lane.phase
                                                                                                          : nullptr;
    const PhaseResume* runResume = resumed && (lane.resumeTag == "move" || lane.resumeTag == "relax") ? &lane.phase
                                                                                                        : nullptr;
    const int first = lane.replica;
    try {
      for (int k = first; k < replicas_; k += lanes_) {
        StudyConfig kCfg = replicaConfig(cfg_, k);
        kCfg.threads = share_.of(lane.index);
        const nlohmann::json kJson = toJson(kCfg);
        const bool resumedHere = k == first;  // the replica a pour/move/relax checkpoint belongs to
        // Progress lines name the replica when there are several.
        RunControl control = opt_.control;
        if (replicas_ > 1 && control.progress)
          control.progress = [this, k](const Progress& p) {
            Progress q = p;
            q.phase = "r" + std::to_string(k + 1) + "/" + std::to_string(replicas_) + " " + p.phase;
            std::lock_guard<std::mutex> g(progressMutex_);
            opt_.control.progress(q);
          };
        if (lanes_ > 1) control.threads = [this, &lane] { return share_.of(lane.index); };
        std::optional<PourInfo> pourInfo;
        // Whether this study pours replica k's packing, and so counts the pour's particle-steps
        // (a packing taken from the cache was paid for by another study; its cost stays in
        // packings[].pour). A resume from one of the pour's checkpoints continues this study's
        // own pour, even when the packing reached the cache before the kill.
        const bool poursPacking = (resumedHere && pourResume) || !fs::exists(packingFile(kJson, cache_));
        setStudy(lane);
        const std::string path = ensurePacking(kCfg, kJson, cache_, control, &pourInfo, lane.cp.get(),
                                               resumedHere ? pourResume : nullptr);
        nlohmann::json header;
        const EngineState packing = loadStateFile(path, header);
        if (lane.stage == "packing") {
          Simulation sim(sceneFor(kCfg));
          sim.loadState(packing);
          int64_t base = 0;
          for (uint8_t im : packing.particles.immobile) base += im;
          const std::string csv = "snapshots/" + replicaPrefix(k) + "packing.csv";
          const Snapshot s = takeSnapshot(sim, "packing", 0, 0, kCfg, {}, opt_.outDir + "/" + csv, csv);
          {
            std::lock_guard<std::mutex> g(resultMutex_);  // publish() of another lane sums and merges
            if (pourInfo && poursPacking) lane.particleSteps += pourInfo->particleSteps;
            lane.part.packings.push_back(PackingResult{k, kCfg.packing.seed, fs::absolute(path).string(),
                                                       static_cast<int64_t>(packing.particles.size()) - base, base,
                                                       pourInfo, s.measured});
          }
          lane.stage = "runs";
          lane.nextRun = 0;
          publish(lane);
          setStudy(lane);
          if (lane.cp) lane.cp->write({{"tag", "between"}});
        }
        const size_t resumedRun = lane.nextRun;
        for (size_t j = lane.nextRun; j < speeds_; ++j) {
          setStudy(lane);
          WallRunOutcome r = runWall(kCfg, packing, cfg_.sweep.speeds[j], opt_.outDir, runTag(k, j), control,
                                     lane.cp.get(), resumedHere && j == resumedRun ? runResume : nullptr);
          {
            std::lock_guard<std::mutex> g(resultMutex_);
            lane.particleSteps += r.particleSteps;
            lane.part.runs.push_back(std::move(r.run));
            lane.part.runReplica.push_back(k);
            lane.part.summaries.push_back(r.summary);
          }
          lane.nextRun = j + 1;
          publish(lane);
          setStudy(lane);
          if (lane.cp) lane.cp->write({{"tag", "between"}});
        }
        if (k + lanes_ < replicas_) {
          lane.replica = k + lanes_;
          lane.stage = "packing";
          lane.nextRun = 0;
        }
      }
      if (lanes_ > 1) {
        // A lane with no replica left says so, or a resume would run its last one again.
        lane.replica = lane.index + lanes_ * laneReplicas(lane.index);
        lane.stage = "done";
        lane.nextRun = 0;
        setStudy(lane);
        if (lane.cp) lane.cp->write({{"tag", "between"}});
      }
    } catch (const NumericalFailure& e) {
      std::string kept = "the checkpoint this session resumed from";
      if (!lane.cp) kept = "no checkpoint (checkpoints are off)";
      else if (lane.cp->written() > 0) kept = "the last good checkpoint (" + lane.cp->lastDescription() + ")";
      else if (!resumed) kept = "no checkpoint of this replica's lane yet: a resume starts it again";
      const std::string who = lanes_ > 1 ? "replica " + std::to_string(lane.replica) + ": " : "";
      throw NumericalFailure(who + e.what() + "; kept " + kept +
                             (lane.cp && (lane.cp->written() > 0 || resumed) ? " in " + lane.cp->path() : std::string()));
    }
  }

  const StudyConfig& cfg_;
  const nlohmann::json& cfgJson_;
  const StudyOptions& opt_;
  const std::string cache_;
  const int replicas_;
  const size_t speeds_;  // wall runs per replica
  const int lanes_;
  const std::string cpPath_;
  const std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
  double wallBefore_ = 0;
  int resumes_ = 0;
  StudyResult base_;  // the study's result before any replica: its config and provenance
  ThreadShare share_;
  std::vector<Lane> lane_;
  mutable std::mutex resultMutex_;  // the lanes' parts, as one lane changes and another merges
  std::mutex progressMutex_;
  std::atomic<bool> failed_{false};
  std::mutex endMutex_;  // how the lanes' threads ended
  std::exception_ptr failure_;
  std::string stops_;
};

nlohmann::json execute(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& opt,
                       const CheckpointData* from) {
  return StudySession(cfg, cfgJson, opt).execute(from);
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
