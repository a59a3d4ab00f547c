#include "tradeoff_probes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace silodem::studies::detail {

Restitution measuredRestitution(const ContactParams& contact, double dt) {
  SceneConfig c;
  c.cylinderRadius = 0;
  c.hasFloor = false;
  c.gravity = {0, 0, 0};
  c.dt = dt;
  c.contact = contact;
  c.contact.mu = 0;  // head on: friction plays no part
  const int phases = 16;
  Restitution r{0, 1e300, -1e300};
  for (int k = 0; k < phases; ++k) {
    Simulation sim(c);
    sim.setMaxOverlapAllowed(0.5);
    const double gap = 0.01 + 0.5 * (k + 0.5) / phases * dt;
    sim.addParticle({-0.5 - gap, 0, 0}, 0.5, 1, false, {0.5, 0, 0});
    sim.addParticle({0.5 + gap, 0, 0}, 0.5, 1, false, {-0.5, 0, 0});
    bool in = false;
    for (int s = 0; s < 1000000; ++s) {
      if (!sim.step(1)) return {};
      const auto& p = sim.particles();
      const bool touching = p.pos[1].x - p.pos[0].x < 1.0;
      if (touching) in = true;
      else if (in) break;
    }
    const double e = sim.particles().vel[1].x - sim.particles().vel[0].x;
    r.mean += e / phases;
    r.min = std::min(r.min, e);
    r.max = std::max(r.max, e);
  }
  return r;
}

double energyDrift(const EngineState& packing, SceneConfig scene) {
  scene.contact.gamma_n = scene.contact.gamma_t = 0;
  scene.contact.mu = scene.contact.mu_wall = 0;
  scene.threads = 1;
  Simulation sim(scene);
  sim.setMaxOverlapAllowed(0.5);
  EngineState st = packing;
  std::mt19937_64 rng(99);
  std::normal_distribution<double> g(0, 0.1);
  for (size_t i = 0; i < st.particles.size(); ++i) {
    if (st.particles.immobile[i]) continue;
    st.particles.vel[i] = {g(rng), g(rng), g(rng)};
    st.particles.omega[i] = {};
  }
  sim.loadState(st);
  if (!sim.step(0)) return std::numeric_limits<double>::quiet_NaN();  // builds the list, so that elasticEnergy() sees the contacts
  auto total = [&] {
    const Observables o = sim.observe();
    return o.kineticTranslational + o.kineticRotational + sim.potentialEnergy() + sim.elasticEnergy();
  };
  const double ke0 = sim.observe().kineticTranslational, e0 = total();
  if (!sim.step(std::max<int64_t>(1, std::llround(0.5 / scene.dt)))) return std::numeric_limits<double>::quiet_NaN();
  return std::fabs(total() - e0) / ke0;
}

}  // namespace silodem::studies::detail
