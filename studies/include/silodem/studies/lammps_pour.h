#pragma once
// A packing poured by LAMMPS (`silodem export lammps --lammps-pour`): silodem's rough base as a
// data file, and an input that pours the grains onto it with `fix pour`, settles them to the
// pour's kinetic-energy threshold and writes a restart file. A restart, unlike a data file,
// keeps every contact's tangential spring, so the wall runs start from the packing as it is,
// with no preload. docs/lammps.md says how this pour follows silodem's and where it differs.
#include <cstdint>
#include <string>

#include "silodem/studies/study_config.h"

namespace silodem::studies {

// fix pour's schedule, as LAMMPS computes it from the deck's numbers: a burst of perBurst
// grains every burstSteps steps, the time a grain takes to fall through the insertion region
// (which rises with the pile). volumeFraction is the `vol` that makes LAMMPS choose perBurst.
struct LammpsPourPlan {
  double rate = 0;            // grains per tau asked for: packing.pour_rate scaled to R
  double rise = 0;            // d/tau: the pile's growth at phi = 0.6, the region's speed
  double zLo = 0, zHi = 0;    // d: the insertion region at the first burst
  double regionRadius = 0;    // d: grain centres within R - 1 d, as silodem inserts them
  int64_t burstSteps = 0;     // fix pour's nfreq
  int64_t perBurst = 0;       // fix pour's nper
  double volumeFraction = 0;  // fix pour's vol
  double insertedRate = 0;    // grains per tau as LAMMPS inserts them: perBurst / (burstSteps dt)
  int64_t pourSteps = 0;      // until the last burst when every burst inserts in full
  int64_t extraBursts = 0;    // bursts more for insertions that failed, up to silodem's pour limit
  int64_t settleCheck = 0;    // steps between quiescence checks after the pour (silodem: 0.2 tau)
  int64_t settleSteps = 0;    // at most: packing.settle_max_time
  double boxTop = 0;          // d: the box must hold the region of the last allowed burst
};

// Throws ConfigError (naming packing.pour_rate) when the rate needs a burst that fills more
// than half the region, where fix pour's random insertion stalls.
LammpsPourPlan lammpsPourPlan(const StudyConfig& cfg);

// The input that pours replica `replica`'s packing (cfg: that replica's config) from
// `baseData`, writes `restart`, and dumps the poured packing into `dumpDir` (grains.dump and
// pairs.dump, the columns of a run's dumps). Its log carries two lines the import reads:
// "silodem-pour: inserted <n> of <N> grains by step <s>" and
// "silodem-pour: ended at step <e>, kinetic energy per grain <k>".
std::string lammpsPourInput(const StudyConfig& cfg, const LammpsPourPlan& plan, int replica,
                            const std::string& baseData, const std::string& restart, const std::string& dumpDir);

}  // namespace silodem::studies
