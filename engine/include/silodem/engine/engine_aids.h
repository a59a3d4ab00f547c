#pragma once
// Switches for tests and benchmarks, kept apart from SceneConfig: a scene says what is
// simulated; these make the engine work harder than its scene needs, to check or measure it.
// None of them changes a trajectory (test_extra_work, test_neighbor check it).
namespace silodem {

struct EngineAids {
  bool rebuildEveryStep = false;  // rebuild the neighbour list every step: the skin must not matter
  // At most this many entries a chunk in the kernels' lane passes (pair_kernel.h; 0: their own
  // 128): the bits must not depend on where an entry falls, in vector lanes or not.
  int laneChunk = 0;
  // A fixed second skin, d (near_list.h; 0: chosen at each near build, near_skin.h): the bits
  // must not depend on it.
  double nearSkin = 0;
  // No hot grains (engine/src/hot_grains.h): every grain's moves decide when the near entries
  // are built. The bits must not depend on it.
  bool noHotGrains = false;
  // Renumber the grains at every scheduled reordering even when they are already in spatial
  // order (the engine then keeps its list, simulation.cpp). The bits must not depend on it.
  bool renumberInOrder = false;
  // Work the scene does not need (`silodem bench --savings`), done anyway to measure what
  // skipping it saves.
  struct ExtraWork {
    bool tangential = false;          // the frictional kernels and their springs even at mu = 0
    bool rotation = false;            // integrate rotation even where no torque can arise
    bool immobilePairs = false;       // list (and compute) pairs of two immobile base grains
    bool perGrainProperties = false;  // read radius and mass per grain even when all are alike
    bool farPairs = false;            // test every listed pair each step, not only the near ones
  } extraWork;
};

}  // namespace silodem
