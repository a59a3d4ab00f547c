#include "silodem/studies/study.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/pour.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/snapshot.h"
#include "silodem/studies/state_file.h"
#include "silodem/studies/wall_run.h"

namespace silodem::studies {

namespace fs = std::filesystem;

namespace {

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

// Only what shapes the packing decides whether a cached one can be reused.
nlohmann::json packingKey(const nlohmann::json& cfgJson) {
  return {{"packing", cfgJson.at("packing")}, {"model", cfgJson.at("model")}};
}

std::string hashHex(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) { h ^= c; h *= 1099511628211ull; }
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace

std::string ensurePacking(const StudyConfig& cfg, const nlohmann::json& cfgJson, const std::string& cacheDir,
                          const RunControl& control, nlohmann::json* pourInfo) {
  const nlohmann::json key = packingKey(cfgJson);
  fs::create_directories(cacheDir);
  const std::string path = cacheDir + "/packing-" + hashHex(key.dump()) + ".state";
  if (fs::exists(path)) {
    nlohmann::json header;
    loadStateFile(path, header);  // throws StateFileError if damaged
    if (header.value("config", nlohmann::json()) == key) {
      if (pourInfo) *pourInfo = header.value("pour", nlohmann::json::object());
      return path;
    }
    throw StateFileError(path + ": packing file was made by a different config (hash collision?); remove it");
  }
  const PourResult r = pourPacking(cfg, control);
  nlohmann::json pour = {{"base_grains", r.baseGrains},
                         {"pour_time", quantity(r.pourTime, "tau")},
                         {"settle_time", quantity(r.settleTime, "tau")},
                         {"kinetic_energy_per_particle", quantity(r.kineticEnergy, "mgd")},
                         {"particle_steps", r.particleSteps},
                         {"wall_seconds", quantity(r.wallSeconds, "s")}};
  saveStateFile(path, r.state, {{"kind", "packing"}, {"config", key}, {"pour", pour}});
  if (pourInfo) *pourInfo = pour;
  return path;
}

nlohmann::json runStudy(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  fs::create_directories(opt.outDir + "/snapshots");
  nlohmann::json result;
  result["schema_version"] = 1;
  result["study"] = cfg.study;
  result["preset"] = cfg.preset;
  result["config"] = cfgJson;
  result["complete"] = false;
  nlohmann::json& prov = result["provenance"];
  prov = {{"version", opt.provenance.version}, {"commit", opt.provenance.commit},
          {"build_type", opt.provenance.buildType}, {"threads", cfg.threads}, {"start_time", isoNow()}};
  int64_t particleSteps = 0;
  auto finishProvenance = [&] {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    prov["end_time"] = isoNow();
    prov["wall_seconds"] = quantity(s, "s");
    prov["particle_steps"] = particleSteps;
    prov["particle_steps_per_second"] = quantity(s > 0 ? particleSteps / s : 0.0, "1/s");
  };
  auto write = [&] { writeFileAtomic(opt.outDir + "/result.json", result.dump(1) + "\n"); };

  nlohmann::json pourInfo;
  const std::string cache = opt.packingCache.empty() ? opt.outDir : opt.packingCache;
  const std::string packingPath = ensurePacking(cfg, cfgJson, cache, opt.control, &pourInfo);
  nlohmann::json header;
  const EngineState packing = loadStateFile(packingPath, header);
  if (pourInfo.contains("particle_steps")) particleSteps += pourInfo["particle_steps"].get<int64_t>();

  {
    Simulation sim(sceneFor(cfg));
    sim.loadState(packing);
    int64_t base = 0;
    for (uint8_t im : packing.particles.immobile) base += im;
    const Snapshot s = takeSnapshot(sim, "packing", 0, 0, cfg, {}, opt.outDir + "/snapshots/packing.csv",
                                    "snapshots/packing.csv");
    result["packing"] = {{"file", fs::absolute(packingPath).string()},
                         {"n_mobile", static_cast<int64_t>(packing.particles.size()) - base},
                         {"n_base", base},
                         {"pour", pourInfo},
                         {"snapshot", s.json}};
    result["summary"]["initial"] = {{"saturation_stress", s.json["saturation_stress"]},
                                    {"height", s.json["height"]},
                                    {"apparent_mass", s.json["apparent_mass"]},
                                    {"janssen", s.json["janssen"]},
                                    {"vanel_clement", s.json["vanel_clement"]}};
  }
  result["runs"] = nlohmann::json::array();
  result["summary"]["runs"] = nlohmann::json::array();
  write();
  int k = 0;
  for (double v : cfg.sweep.speeds) {
    if (cfg.study == "pour") break;
    const std::string tag = "run" + std::to_string(k++);
    WallRunResult r = runWall(cfg, packing, v, opt.outDir, tag, opt.control);
    particleSteps += r.particleSteps;
    result["runs"].push_back(std::move(r.run));
    result["summary"]["runs"].push_back(std::move(r.summary));
    finishProvenance();
    write();
  }
  result["complete"] = true;
  finishProvenance();
  write();
  return result;
}

}  // namespace silodem::studies
