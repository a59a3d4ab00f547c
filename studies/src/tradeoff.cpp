// The tradeoff study's grid: which settings it runs, in which order, from which packing, and
// which of each sweep is the reference (tradeoff.h). Running them is tradeoff_runner.cpp's.
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/tradeoff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include "silodem/studies/folder_lock.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"
#include "tradeoff_runner.h"

namespace silodem::studies {

namespace {

using detail::TradeoffRunner;
using detail::TradeoffSettingSpec;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<double> withValue(std::vector<double> v, double x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  return v;
}

double mostAccurate(const std::vector<double>& v, bool small) {
  return small ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end());
}

void runGrid(TradeoffRunner& runner, const TradeoffConfig& t) {
  const StudyConfig c0 = runner.baseConfig();
  runner.checkpoint();

  // The base packing, poured to the loosest threshold of the settle sweep and settled on to each
  // tighter one; the state at the base threshold is the base packing.
  std::vector<double> thresholds = withValue(t.settle_thresholds, t.settle_threshold);
  std::sort(thresholds.begin(), thresholds.end(), std::greater<double>());
  StudyConfig pc = c0;
  pc.packing.settle_threshold = thresholds.front();
  std::fprintf(stderr, "tradeoff: the base packing (N = %d, R = %g d)...\n", pc.packing.n, pc.packing.radius);
  TradeoffPacking info;
  double pourSeconds = 0;
  std::map<double, EngineState> byThreshold;
  std::map<double, double> secondsTo;
  byThreshold[thresholds.front()] = runner.packing(pc, "base", &info, &pourSeconds);
  secondsTo[thresholds.front()] = pourSeconds;
  {
    Simulation sim(sceneFor(pc));
    sim.setMaxOverlapAllowed(pc.model.max_overlap);
    sim.loadState(byThreshold[thresholds.front()]);
    double secs = pourSeconds;
    for (size_t k = 1; k < thresholds.size(); ++k) {
      const auto t0 = Clock::now();
      NumericalError err;
      if (!settle(sim, thresholds[k], pc.packing.settle_max_time, std::max<int64_t>(1, std::llround(0.2 / pc.model.dt)),
                  &err))
        throw StudyError("tradeoff: the base packing did not settle to " + formatNumber(thresholds[k], 3) + " mgd" +
                         (err.quantity.empty() ? "" : ": " + err.message()));
      secs += since(t0);
      byThreshold[thresholds[k]] = detail::restartedAtZero(sim.saveState());
      secondsTo[thresholds[k]] = secs;
    }
  }
  info.settledOnTo = t.settle_threshold;
  info.settleSeconds = secondsTo.at(t.settle_threshold) - pourSeconds;
  runner.addPacking(info);
  const EngineState& basePacking = byThreshold.at(t.settle_threshold);

  auto setting = [&](const std::string& sweep, double value, const StudyConfig& cfg, const EngineState* packing,
                     const std::string& packingName = "base") {
    TradeoffSettingSpec s;
    s.sweep = sweep;
    s.value = value;
    s.cfg = cfg;
    s.packing = packing;
    s.packingName = packingName;
    s.packingSeconds = secondsTo.at(t.settle_threshold);
    s.replicas = t.replicas;
    s.tag = sweep + "_" + formatNumber(value, 3);
    return s;
  };

  // The base run first: every sweep's base value is this run.
  {
    TradeoffSettingSpec s = setting("base", 0, c0, &basePacking);
    s.tag = "base";
    runner.record(s, false, true);
  }

  if (!t.dts.empty()) {
    const std::vector<double> v = withValue(t.dts, c0.model.dt);
    for (double dt : v) {
      StudyConfig c = c0;
      c.model.dt = dt;
      runner.record(setting("dt", dt, c, &basePacking), dt == mostAccurate(v, true), false);
    }
  }
  if (!t.kns.empty()) {
    const std::vector<double> v = withValue(t.kns, c0.model.contact.kn);
    for (double kn : v) {
      StudyConfig c = c0;
      const double f = kn / c0.model.contact.kn;
      c.model.contact.kn = kn;
      c.model.contact.kt = c0.model.contact.kt * f;
      c.model.contact.gamma_n = c0.model.contact.gamma_n * std::sqrt(f);
      c.model.contact.gamma_t = c0.model.contact.gamma_t * std::sqrt(f);
      c.model.dt = c0.model.dt / std::sqrt(f);
      TradeoffSettingSpec s = setting("kn", kn, c, &basePacking);
      s.resettle = kn != c0.model.contact.kn;
      runner.record(s, kn == mostAccurate(v, false), false);
    }
  }
  if (!t.skins.empty()) {
    const std::vector<double> v = withValue(t.skins, c0.model.skin);
    for (double skin : v) {
      StudyConfig c = c0;
      c.model.skin = skin;
      // Skin changes the cost only; the base skin is the reference.
      runner.record(setting("skin", skin, c, &basePacking), skin == c0.model.skin, false);
    }
  }
  if (!t.settle_thresholds.empty()) {
    for (double th : thresholds) {
      StudyConfig c = c0;
      c.packing.settle_threshold = th;
      c.sweep.relax_threshold = th;
      TradeoffSettingSpec s = setting("settle_threshold", th, c, &byThreshold.at(th),
                                      th == t.settle_threshold ? "base" : "settled_to_" + formatNumber(th, 3));
      s.packingSeconds = secondsTo.at(th);
      s.packingShared = th == t.settle_threshold;
      runner.record(s, th == thresholds.back(), false);
    }
  }
  // Packings of other sizes, from the cache or poured as they are needed.
  std::map<int, EngineState> sized;
  if (!t.sizes.empty()) {
    std::vector<int> v = t.sizes;
    if (std::find(v.begin(), v.end(), t.n) == v.end()) v.push_back(t.n);
    const int nRef = *std::max_element(v.begin(), v.end());
    for (int n : v) {
      StudyConfig c = c0;
      c.packing.n = n;
      c.packing.radius = t.radius * std::cbrt(static_cast<double>(n) / t.n);
      const EngineState* packing = &basePacking;
      std::string packingName = "base";
      double packSecs = secondsTo.at(t.settle_threshold);
      if (n != t.n) {
        runner.checkpoint();
        std::fprintf(stderr, "tradeoff: packing N = %d, R = %.3g d...\n", n, c.packing.radius);
        packingName = "size_" + std::to_string(n);
        try {
          TradeoffPacking pinfo;
          sized[n] = runner.packing(c, packingName, &pinfo, &packSecs);
          runner.addPacking(pinfo);
          packing = &sized[n];
        } catch (const StudyError& e) {
          runner.recordPackingFailure("size", n, packingName, n == nRef, e.what());
          continue;
        }
      }
      TradeoffSettingSpec s = setting("size", n, c, packing, packingName);
      s.packingSeconds = packSecs;
      s.packingShared = n == t.n;
      runner.record(s, n == nRef, false);
    }
  }
  if (!t.speeds.empty()) {
    const std::vector<double> v = withValue(t.speeds, t.wall_speed);
    for (double sp : v) {
      StudyConfig c = c0;
      c.sweep.speeds = {sp};
      runner.record(setting("wall_speed", sp, c, &basePacking), sp == mostAccurate(v, true), false);
    }
  }
  // With one run a setting, the noise of a run is measured apart: the base setting again from
  // nudged packings (with several, each setting's replicas measure it).
  if (t.replicas == 1) {
    for (int k = 1; k <= t.noise_replicas; ++k) {
      TradeoffSettingSpec s = setting("replica", k, c0, &basePacking);
      s.firstNudge = k;
      s.replicas = 1;
      s.tag = "replica_nudged_1e-9_" + std::to_string(k);
      runner.record(s, false, false);
    }
  }
  EngineState reseeded;
  if (t.seed_replica) {
    runner.checkpoint();
    StudyConfig c = c0;
    c.packing.seed = c0.packing.seed + 1;
    std::fprintf(stderr, "tradeoff: the seed replica's packing...\n");
    try {
      TradeoffPacking pinfo;
      double secs = 0;
      reseeded = runner.packing(c, "seed+1", &pinfo, &secs);
      runner.addPacking(pinfo);
      TradeoffSettingSpec s = setting("replica", -1, c, &reseeded, "seed+1");
      s.tag = "seed+1";
      s.packingSeconds = secs;
      s.packingShared = false;
      s.replicas = 1;
      runner.record(s, false, false);
    } catch (const StudyError& e) {
      runner.recordPackingFailure("replica", -1, "seed+1", false, e.what());
    }
  }
}

// One session of the tradeoff, fresh (`from` null) or continuing a checkpoint.
TradeoffResult execute(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options,
                       const CheckpointData* from) {
  if (cfg.study != "tradeoff") throw StudyError("tradeoff: the config is of study " + cfg.study);
  std::filesystem::create_directories(options.outDir);
  FolderLock lock(options.outDir);
  TradeoffRunner runner(cfg, cfgJson, options, from);
  try {
    runGrid(runner, cfg.tradeoff);
  } catch (const StopRequested&) {
    // The checkpoint is written; result.json shows what was done so far.
    runner.writeResult(false);
    throw;
  }
  return runner.finish();
}

}  // namespace

TradeoffResult runTradeoff(const StudyConfig& cfg, const nlohmann::json& cfgJson, const StudyOptions& options) {
  return execute(cfg, cfgJson, options, nullptr);
}

TradeoffResult resumeTradeoff(const StudyConfig& cfg, const nlohmann::json& cfgJson, const CheckpointData& checkpoint,
                              const StudyOptions& options) {
  return execute(cfg, cfgJson, options, &checkpoint);
}

}  // namespace silodem::studies
