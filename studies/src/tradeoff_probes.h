#pragma once
// Properties of the contact model and dt alone, measured apart from the tradeoff's runs
// (tradeoff.h) and without their chaos: the restitution the model really produces, and the
// integration error of its energy.
#include <limits>

#include "silodem/engine/simulation.h"

namespace silodem::studies::detail {

// Head-on collision of two equal spheres at 1 d/tau, over 16 impact phases (where within a
// step the surfaces meet). All NaN when a step fails.
struct Restitution {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double mean = kNaN, min = kNaN, max = kNaN;  // over the impact phases
};
Restitution measuredRestitution(const ContactParams& contact, double dt);

// The packing with dissipation and friction off, grains given random velocities (rms 0.1 d/tau
// per component), run for 0.5 tau: |E(end) - E(0)| / E_kin(0), E = kinetic + potential +
// elastic. NaN when a step fails.
double energyDrift(const EngineState& packing, SceneConfig scene);

}  // namespace silodem::studies::detail
