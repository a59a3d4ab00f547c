#include "silodem/studies/lammps_pour.h"

#include <algorithm>
#include <cmath>

#include "silodem/studies/config_io.h"
#include "lammps_input_lines.h"

namespace silodem::studies {

namespace {

using lammps_lines::number;

constexpr double kGrainVolume = M_PI / 6.0;  // d^3: fix pour's volume of a grain of diameter 1 d

// The LAMMPS seed of a silodem seed: fix pour takes 1 .. 2^31 - 2.
int64_t lammpsPourSeed(uint64_t seed) { return 1 + static_cast<int64_t>(seed % 2147483646ULL); }

}  // namespace

LammpsPourPlan lammpsPourPlan(const StudyConfig& cfg) {
  const PackingConfig& pc = cfg.packing;
  const double dt = cfg.model.dt, area = M_PI * pc.radius * pc.radius;
  LammpsPourPlan p;
  // silodem's pour (pour.cpp): the same rate per cross-section, the region insert_gap above the
  // surface a pile at phi = 0.6 would have, insert_height tall, centres within R - 1 d.
  p.rate = pc.pour_rate * (pc.radius / 5.0) * (pc.radius / 5.0);
  p.rise = p.rate * kGrainVolume / (0.6 * area);
  p.zLo = pc.base_height + pc.insert_gap;
  p.zHi = p.zLo + pc.insert_height;
  p.regionRadius = pc.radius - 1.0;
  // fix pour bursts once a grain released at the top (at release_speed) has fallen to the
  // bottom of the rising region: t from zHi - v t - t^2 / 2 = zLo + rise t (g = 1), rounded
  // to steps as LAMMPS rounds it.
  const double vRel = -pc.release_speed - p.rise;
  const double fall = vRel + std::sqrt(vRel * vRel + 2.0 * pc.insert_height);
  p.burstSteps = std::max<int64_t>(1, static_cast<int64_t>(fall / dt + 0.5));
  p.perBurst = std::max<int64_t>(1, std::llround(p.rate * static_cast<double>(p.burstSteps) * dt));
  const double regionVolume = M_PI * p.regionRadius * p.regionRadius * pc.insert_height;
  // Half a grain above perBurst, so that LAMMPS's truncation gives perBurst whatever the rounding.
  p.volumeFraction = (static_cast<double>(p.perBurst) + 0.5) * kGrainVolume / regionVolume;
  if (p.volumeFraction > 0.5)
    throw ConfigError("packing.pour_rate", number(pc.pour_rate),
                      "a rate whose bursts fill at most half of LAMMPS's insertion region",
                      "each burst of " + std::to_string(p.perBurst) + " grains would fill " +
                          number(p.volumeFraction) + " of the region (R - 1 d wide, packing.insert_height = " +
                          number(pc.insert_height) + " d tall), where fix pour's random placement stalls");
  p.insertedRate = static_cast<double>(p.perBurst) / (static_cast<double>(p.burstSteps) * dt);
  // LAMMPS's last burst when every burst inserts in full: step 1 + (N - 1) / nper bursts later.
  const int64_t bursts = (pc.n - 1) / p.perBurst;
  p.pourSteps = 1 + bursts * p.burstSteps;
  // silodem gives up on a pour after twice n / rate and 50 tau more; so does the deck.
  const double limitSteps = (2.0 * pc.n / p.rate + 50.0) / dt;
  p.extraBursts = std::max<int64_t>(
      1, static_cast<int64_t>(std::ceil((limitSteps - static_cast<double>(p.pourSteps)) / p.burstSteps)));
  p.settleCheck = std::max<int64_t>(1, std::llround(0.2 / dt));
  p.settleSteps = std::max<int64_t>(1, std::llround(pc.settle_max_time / dt));
  const double lastBurst = static_cast<double>(p.pourSteps + p.extraBursts * p.burstSteps) * dt;
  p.boxTop = p.zHi + p.rise * lastBurst + 1.0;
  return p;
}

std::string lammpsPourInput(const StudyConfig& cfg, const LammpsPourPlan& p, int replica, const std::string& baseData,
                            const std::string& restart, const std::string& dumpDir) {
  const PackingConfig& pc = cfg.packing;
  const std::string n = number(static_cast<int64_t>(pc.n));
  const std::string density = number(1.0 / kGrainVolume);  // unit mass in a grain of unit diameter
  std::string s;
  auto line = [&s](const std::string& l) { s += l + "\n"; };
  line("# silodem export: the pour of replica " + std::to_string(replica) + " (seed " + std::to_string(pc.seed) +
       "), N = " + n + " grains onto silodem's base. Generated; see README and manifest.json.");
  s += lammps_lines::scene(cfg, baseData, false, p.settleCheck);
  line("variable nm equal count(mobile)");
  // The region at the first burst; fix pour raises it at `rate` (the pile's growth) and gives
  // each grain the speed it would have had falling from the region's top at release_speed.
  line("region ins cylinder z 0 0 " + number(p.regionRadius) + " " + number(p.zLo) + " " + number(p.zHi) +
       " units box");
  line("fix ins mobile pour " + n + " 1 " + number(lammpsPourSeed(pc.seed)) + " region ins vol " +
       number(p.volumeFraction) + " 100 diam one 1 dens " + density + " " + density + " vel 0 0 0 0 " +
       number(-pc.release_speed) + " rate " + number(p.rise));
  line("run " + number(p.pourSteps));
  // Bursts that could not place every grain leave some for later bursts: run burst by burst
  // until all are in, at most to silodem's pour limit.
  line("variable more loop " + number(p.extraBursts));
  line("label pouring");
  line("if \"${nm} >= " + n + "\" then \"jump SELF poured\"");
  line("run " + number(p.burstSteps));
  line("next more");
  line("jump SELF pouring");
  line("label poured");
  line("print \"silodem-pour: inserted ${nm} of " + n + " grains by step $(step)\"");
  line("unfix ins");
  line("fix settle all halt " + number(p.settleCheck) + " v_keg <= " + number(pc.settle_threshold) +
       " error continue");
  line("run " + number(p.settleSteps));
  line("unfix settle");
  line("print \"silodem-pour: ended at step $(step), kinetic energy per grain $(v_keg:%.17g)\"");
  line("write_restart " + restart);
  // The packing as poured, with the forces a run's setup gives it: a run's step-0 dump is the same.
  s += lammps_lines::dumps(dumpDir + "/grains.dump", dumpDir + "/pairs.dump");
  line("run 0");
  return s;
}

}  // namespace silodem::studies
