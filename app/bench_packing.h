#pragma once
// The packings `silodem bench` times, and how it times them.
#include <cstdint>
#include <string>
#include <vector>

#include "silodem/engine/simulation.h"

namespace silodem::app {

struct Packing {
  double radius;
  EngineState state;
  SceneConfig config;
};

struct Timing {
  int threads;
  double seconds;
  double rate;  // particle-steps per second
  int64_t rebuilds;
  double neighborsPerParticle;
  double nearPerParticle;  // list entries within the second skin, which the pair stage walks
  double contactsPerParticle;
  StageTimings stages;   // wall time per stage over the timed steps (thread 0's view)
  std::vector<StageTimings> threadStages;  // each thread's stages within the steps
  size_t engineBytes;    // what the engine holds for the scene
  int activeThreads;     // the team the engine ended on
};

// The scene of a bench variant: "paper" (the paper's friction) or "frictionless".
SceneConfig benchConfig(double radius, const std::string& variant);

// A dense packing of n grains in a cylinder of this radius, settled under the variant's model;
// cached in cacheDir (when not empty), since settling costs far more than the timing.
Packing buildPacking(int n, double radius, const std::string& variant, const std::string& cacheDir);

// `steps` steps from the packing on `threads` threads, after 200 warm-up steps, doing `extra`
// work besides what the scene needs.
Timing timeSteps(const Packing& pk, int threads, int steps, const EngineAids::ExtraWork& extra = {},
                 bool fixedTeam = false);

}  // namespace silodem::app
