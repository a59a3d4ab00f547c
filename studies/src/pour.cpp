#include "silodem/studies/pour.h"

#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"

namespace silodem::studies {

namespace {

using Clock = std::chrono::steady_clock;

// Tries to place `count` grains in the insertion region without overlapping anything there.
int insertBatch(Simulation& sim, int count, double rMax, double zLo, double zHi, double speed,
                std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(-rMax, rMax), uz(zLo, zHi);
  // Only grains near the region can be in the way: collect them once per batch.
  std::vector<Vec3> near;
  const ParticleArrays& p = sim.particles();
  for (size_t i = 0; i < p.size(); ++i)
    if (p.pos[i].z > zLo - 1.0) near.push_back(p.pos[i]);
  int placed = 0;
  for (int k = 0; k < count; ++k) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Vec3 c{ux(rng), ux(rng), uz(rng)};
      if (c.x * c.x + c.y * c.y > rMax * rMax) continue;
      bool free = true;
      for (const Vec3& q : near)
        if (norm2(q - c) < 1.0) { free = false; break; }
      if (!free) continue;
      sim.addParticle(c, 0.5, 1.0, false, {0, 0, -speed});
      near.push_back(c);
      ++placed;
      break;
    }
  }
  return placed;
}

// The base first, from the pour's own generator, so the insertions that follow draw after it.
int addPourBase(Simulation& sim, const PackingConfig& pc, std::mt19937_64& rng) {
  BaseSpec base;
  base.radius = pc.radius;
  base.height = pc.base_height;
  return addRoughBase(sim, base, rng);
}

[[noreturn]] void numericalFailure(const NumericalError& e, const char* phase) {
  throw NumericalFailure(std::string(phase) + ": " + e.message());
}

}  // namespace

EngineState pourBase(const StudyConfig& cfg) {
  Simulation sim(sceneFor(cfg));
  std::mt19937_64 rng(cfg.packing.seed);
  addPourBase(sim, cfg.packing, rng);
  return sim.saveState();
}

PourResult pourPacking(const StudyConfig& cfg, const RunControl& control, Checkpointer* cp,
                       const PhaseResume* resume) {
  const PackingConfig& pc = cfg.packing;
  Simulation sim(sceneFor(cfg));
  sim.setMaxOverlapAllowed(cfg.model.max_overlap);
  std::mt19937_64 rng(pc.seed);
  PourResult res;
  const auto t0 = Clock::now();
  auto lastReport = t0;
  int64_t particleSteps = 0;
  double wallBefore = 0;  // s spent in earlier sessions of this pour
  // Rate and ETA count this session only (a resumed one starts part-way).
  int64_t steps0 = -1;
  double fraction0 = 0;
  double lastKineticEnergy = -1;  // of the settle's last check, for the progress line
  auto phaseStart = t0;
  auto report = [&](const char* phase, double simTime, double fraction) {
    if (!control.progress) return;
    const auto now = Clock::now();
    if (steps0 < 0) { steps0 = particleSteps; fraction0 = fraction; phaseStart = lastReport = now; }
    if (std::chrono::duration<double>(now - lastReport).count() < control.progressInterval) return;
    lastReport = now;
    const double s = std::chrono::duration<double>(now - phaseStart).count();
    const double f = fraction - fraction0;
    Progress pr{phase, simTime, 0, fraction, (particleSteps - steps0) / std::max(s, 1e-9),
                f > 0 ? s * (1 - fraction) / f : -1, lastKineticEnergy};
    control.progress(pr);
  };
  auto wallSeconds = [&] { return wallBefore + std::chrono::duration<double>(Clock::now() - t0).count(); };

  // A steady pour: the rate scales with the cross-section so grains fall the same few d at
  // any R. The region sits insert_gap above the free surface estimated from the grains
  // already in (phi ~ 0.6), so it rises with the pile.
  const double rate = pc.pour_rate * (pc.radius / 5.0) * (pc.radius / 5.0);
  const double batchTime = 0.1;
  const int64_t batchSteps = std::max<int64_t>(1, std::llround(batchTime / cfg.model.dt));
  const int64_t settleSteps = std::max<int64_t>(1, std::llround(0.2 / cfg.model.dt));
  const double rMax = pc.radius - 1.0;
  const double grainVolume = M_PI / 6.0;
  const double area = M_PI * pc.radius * pc.radius;
  // Nothing is ever inserted above the region for the last grain.
  const double energyLimit = kineticEnergyLimit(
      pc.base_height + pc.n * grainVolume / (0.6 * area) + pc.insert_gap + pc.insert_height, pc.release_speed);

  // The loop state, all of it in integer steps or exactly stored doubles, so that a checkpoint
  // taken at any chunk boundary resumes the very same schedule.
  std::string stage = "pour";
  double owed = 0;
  int inserted = 0;
  int64_t batchLeft = 0;   // steps left of the current insertion batch; 0: insert next
  int64_t chunkLeft = 0;   // settling: steps left until the next quiescence check
  double settleStart = 0;

  if (resume) {
    const nlohmann::json& ph = resume->phase;
    try {
      stage = ph.at("tag").get<std::string>();
      res.baseGrains = ph.at("base_grains").get<int>();
      particleSteps = ph.at("particle_steps").get<int64_t>();
      wallBefore = readExactNumber(ph.at("wall_seconds"));
      if (stage == "pour") {
        owed = readExactNumber(ph.at("owed"));
        inserted = ph.at("inserted").get<int>();
        batchLeft = ph.at("batch_left").get<int64_t>();
        std::istringstream r(ph.at("rng").get<std::string>());
        r >> rng;
        if (!r) throw StateFileError("the random generator state does not read");
      } else if (stage == "settle") {
        chunkLeft = ph.at("chunk_left").get<int64_t>();
        settleStart = readExactNumber(ph.at("settle_start"));
        res.pourTime = readExactNumber(ph.at("pour_time"));
        inserted = pc.n;
      } else {
        throw StateFileError("phase \"" + stage + "\" is not a pour phase");
      }
    } catch (const nlohmann::json::exception& e) {
      throw StateFileError(resume->source + ": checkpoint of the pour is incomplete: " + e.what());
    } catch (const StateFileError& e) {
      throw StateFileError(resume->source + ": checkpoint of the pour: " + e.what());
    }
    const size_t expect = static_cast<size_t>(res.baseGrains) + static_cast<size_t>(inserted);
    if (resume->state.particles.size() != expect || inserted < 0 || inserted > pc.n || batchLeft < 0 ||
        batchLeft > batchSteps || chunkLeft < 0 || chunkLeft > settleSteps)
      throw StateFileError(resume->source + ": checkpoint of the pour does not match its config (" +
                           std::to_string(resume->state.particles.size()) + " particles, expected " +
                           std::to_string(expect) + ")");
    try {
      sim.loadState(resume->state);
    } catch (const std::invalid_argument& e) {
      throw StateFileError(resume->source + ": checkpoint of the pour: " + e.what());
    }
  } else {
    res.baseGrains = addPourBase(sim, pc, rng);
  }

  auto checkpoint = [&] {
    if (!cp || !cp->due()) return;
    nlohmann::json ph = {{"tag", stage}, {"base_grains", res.baseGrains}, {"particle_steps", particleSteps},
                         {"wall_seconds", exactNumber(wallSeconds())}};
    if (stage == "pour") {
      std::ostringstream w;
      w << rng;
      ph["owed"] = exactNumber(owed);
      ph["inserted"] = inserted;
      ph["batch_left"] = batchLeft;
      ph["rng"] = w.str();
    } else {
      ph["chunk_left"] = chunkLeft;
      ph["settle_start"] = exactNumber(settleStart);
      ph["pour_time"] = exactNumber(res.pourTime);
    }
    cp->write(ph, sim.saveState());
  };
  NumericalError err;
  auto advance = [&](int64_t steps, const char* phase) {
    applyThreads(control, sim);
    if (!sim.step(steps, &err)) numericalFailure(err, phase);
    particleSteps += steps * static_cast<int64_t>(sim.particles().size());
    checkKineticEnergy(sim, energyLimit, phase);
  };

  // The pour should take n/rate; twice that and 50 tau more means grains can no longer be
  // placed (a full insertion region), and without a limit such a pour would never end.
  const double pourLimit = 2 * pc.n / rate + 50;
  if (stage == "pour") {
    for (;;) {
      if (batchLeft == 0) {
        if (inserted >= pc.n) break;
        if (sim.time() > pourLimit) {
          std::ostringstream m;
          m << "the pour did not finish: " << inserted << " of packing.n = " << pc.n << " grains placed after "
            << sim.time() << " tau (limit " << pourLimit << " tau: twice n / packing.pour_rate, plus 50 tau); "
            << "the insertion region may be full: raise packing.insert_height or lower packing.pour_rate";
          throw StudyError(m.str());
        }
        owed += rate * batchTime;
        const int want = std::min(pc.n - inserted, static_cast<int>(owed));
        if (want > 0) {
          const double surface = pc.base_height + inserted * grainVolume / (0.6 * area);
          const double zLo = surface + pc.insert_gap;
          const int got = insertBatch(sim, want, rMax, zLo, zLo + pc.insert_height, pc.release_speed, rng);
          inserted += got;
          owed -= got;
        }
        batchLeft = batchSteps;
      }
      const int64_t s = std::min(batchLeft, kChunkSteps);
      advance(s, "pour");
      batchLeft -= s;
      report("pour", sim.time(), static_cast<double>(inserted) / pc.n);
      checkpoint();
    }
    res.pourTime = sim.time();
    settleStart = sim.time();
    stage = "settle";
    steps0 = -1;
  }

  for (;;) {
    if (chunkLeft == 0) {
      res.kineticEnergy = kineticEnergyPerParticle(sim);
      lastKineticEnergy = res.kineticEnergy;
      if (res.kineticEnergy <= pc.settle_threshold) break;
      if (sim.time() - settleStart > pc.settle_max_time) {
        std::ostringstream m;
        m << "the packing did not settle: kinetic energy per grain " << res.kineticEnergy << " mgd after "
          << pc.settle_max_time << " tau (packing.settle_threshold = " << pc.settle_threshold
          << "); raise packing.settle_max_time or packing.settle_threshold";
        throw StudyError(m.str());
      }
      chunkLeft = settleSteps;
    }
    const int64_t s = std::min(chunkLeft, kChunkSteps);
    advance(s, "settle");
    chunkLeft -= s;
    report("settle", sim.time() - settleStart, (sim.time() - settleStart) / pc.settle_max_time);
    checkpoint();
  }
  res.settleTime = sim.time() - settleStart;
  res.state = sim.saveState();
  // Every run starts its clock at the packing: t = 0, no wall program.
  res.state.time = 0;
  res.state.programStart = 0;
  res.state.program = WallProgram();
  res.particleSteps = particleSteps;
  res.wallSeconds = wallSeconds();
  return res;
}

}  // namespace silodem::studies
