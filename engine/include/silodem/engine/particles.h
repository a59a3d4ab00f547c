#pragma once
// Particle state as a structure of arrays: what the step touches every time, field by field.
#include <cstdint>
#include <vector>

#include "silodem/engine/cache_line_vector.h"
#include "silodem/engine/vec3.h"

namespace silodem {

// `Array<T>`: the vector type of every field.
template <template <class> class Array>
struct BasicParticleArrays {
  // hot: read or written every step
  Array<Vec3> pos, vel, omega, force, torque;
  Array<double> radius, invMass, invInertia;
  Array<uint8_t> immobile;  // 1: base particle, never integrated
  // cold: bookkeeping
  Array<double> mass;
  Array<int64_t> id;  // stable identity, survives any reordering

  size_t size() const { return pos.size(); }
};

template <class T>
using PlainVector = std::vector<T>;

// What the engine shows and takes (particles(), EngineState).
using ParticleArrays = BasicParticleArrays<PlainVector>;
// The engine's own, each array on cache lines of its own (cache_line_vector.h).
using EngineParticles = BasicParticleArrays<CacheLineVector>;

}  // namespace silodem
