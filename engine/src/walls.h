#pragma once
// The side wall and the floor as types: each holds its geometry, its contact springs (one per
// particle slot, when the walls have friction) and the vertical force of the last step per
// slot, for observe(). The contact law itself is the step's (Simulation::Impl::wallContacts).
#include <vector>

#include "silodem/engine/cache_line_vector.h"
#include "silodem/engine/vec3.h"

namespace silodem {

// A cylinder of radius R about the z axis, sliding along it at the wall program's velocity.
struct CylinderWall {
  double radius = 0;  // R, d; <= 0: no side wall
  CacheLineVector<Vec3> springs;
  CacheLineVector<double> fz;
  bool present() const { return radius > 0; }
};

// The plane z = floorZ under the base, at rest.
struct PlaneWall {
  bool exists = false;
  double z = 0;
  CacheLineVector<Vec3> springs;
  CacheLineVector<double> fz;
  bool present() const { return exists; }
};

}  // namespace silodem
