#pragma once
// The scene of the analytic impact tests: no walls, no floor, no gravity.
#include "silodem/engine/simulation.h"

namespace silodem::testing {

inline SceneConfig freeSpace(double dt = 1e-4) {
  SceneConfig c;
  c.cylinderRadius = 0;
  c.hasFloor = false;
  c.gravity = {0, 0, 0};
  c.dt = dt;
  return c;
}

}  // namespace silodem::testing
