#pragma once
// From a study's typed config to the engine's scene: the one place they meet.
#include "silodem/engine/simulation.h"
#include "silodem/studies/study_config.h"

namespace silodem::studies {

inline SceneConfig sceneFor(const StudyConfig& c) {
  SceneConfig s;
  s.cylinderRadius = c.packing.radius;
  s.hasFloor = true;
  s.floorZ = 0;
  s.dt = c.model.dt;
  s.contact = c.model.contact;
  s.skin = c.model.skin;
  s.threads = c.threads;
  return s;
}

}  // namespace silodem::studies
