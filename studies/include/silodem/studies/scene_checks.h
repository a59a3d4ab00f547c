#pragma once
// Checks of a scene before it is stepped. A start with overlapping grains stores spring energy
// 1/2 k_n delta^2 that the first steps turn into speed (31 d/tau for a 10 % overlap at the
// paper's k_n): the engine survives it, the physics does not. Such a start is refused here,
// with the pair and the overlap named, rather than pushed apart silently.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "silodem/engine/simulation.h"
#include "silodem/studies/run_control.h"

namespace silodem::studies {

// The largest overlap of a scene, over the contacts the engine would compute: mobile-mobile and
// mobile-immobile pairs, mobile grains against the side wall and the floor. Pairs of two
// immobile grains (the base) are never computed by the engine and are not looked at.
struct WorstOverlap {
  double overlap = 0;                  // d; 0 when nothing overlaps
  ContactKind kind = ContactKind::Pair;
  int64_t index = -1, partnerIndex = -1;  // engine order; partner -1 for a wall or none
  int64_t id = -1, partnerId = -1;        // ParticleArrays::id
  std::string describe() const;        // "particles 3 and 7 overlap by 0.1 d", ...
};
WorstOverlap worstOverlap(const ParticleArrays& particles, const SceneConfig& scene);

// Thrown by requireNoOverlap: a StudyError, so studies report it like any unreachable goal.
struct OverlapError : StudyError {
  OverlapError(const WorstOverlap& worst, double tolerance);
  WorstOverlap worst;
  double tolerance;
};

// Throws OverlapError if any overlap exceeds `tolerance` (d). A freshly built scene should
// pass 0; a settled packing carries static overlaps of about (load per contact)/k_n, so a
// restored one needs a tolerance above those (a tenth of model.max_overlap is ample).
void requireNoOverlap(const ParticleArrays& particles, const SceneConfig& scene, double tolerance = 0);

}  // namespace silodem::studies
