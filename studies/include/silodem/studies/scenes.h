#pragma once
// Scene builders shared by studies, tests and the benchmark: the rough base, simple columns
// of grains, and settling to quiescence. They use only the engine's public API.
#include <cstdint>
#include <random>

#include "silodem/engine/simulation.h"

namespace silodem::studies {

struct BaseSpec {
  double radius = 10;       // cylinder radius R, d
  double height = 2;        // thickness of the layer of immobile grains, d
  double diameter = 1;      // grain diameter, d
  int attemptsPerGrain = 200;
};

// Random sequential insertion of non-overlapping immobile grains with centres in
// [a, height - a] and inside R - a: a randomly arranged rough base. Returns the count added.
int addRoughBase(Simulation& sim, const BaseSpec& spec, std::mt19937_64& rng);

// Mobile grains on a jittered square lattice filling the cylinder from zBottom up, `count` of
// them; spacing > d so nothing starts overlapping. Returns the z of the highest centre.
double addLatticeColumn(Simulation& sim, double radius, double zBottom, int count, double spacing,
                        std::mt19937_64& rng, double diameter = 1);

// A scene of `config` (its cylinder radius) with a rough base and `count` lattice grains from
// zBottom up: the starting point of tests and the benchmark (which may pass engine aids).
Simulation baseAndColumn(const SceneConfig& config, int count, uint64_t seed, double zBottom = 3.0,
                         double spacing = 1.1, const EngineAids& aids = {});

// Kinetic energy per mobile particle (translational + rotational), mgd.
double kineticEnergyPerParticle(const Simulation& sim);

// Runs until the kinetic energy per particle is at most `threshold` (checked every
// `checkEvery` steps) or `maxTime` tau passes. Returns true if it settled.
bool settle(Simulation& sim, double threshold, double maxTime, int64_t checkEvery = 1000,
            NumericalError* error = nullptr);

}  // namespace silodem::studies
