#pragma once
// Particle state as a structure of arrays: what the step touches every time, field by field.
#include <cstdint>
#include <vector>

#include "silodem/engine/vec3.h"

namespace silodem {

struct ParticleArrays {
  // hot: read or written every step
  std::vector<Vec3> pos, vel, omega, force, torque;
  std::vector<double> radius, invMass, invInertia;
  std::vector<uint8_t> immobile;  // 1: base particle, never integrated
  // cold: bookkeeping
  std::vector<double> mass;
  std::vector<int64_t> id;  // stable identity, survives any reordering

  size_t size() const { return pos.size(); }
};

}  // namespace silodem
