#pragma once
// Typed configuration of every study. Filled from a preset, then a JSON file, then --set
// overrides (config_io.h); the engine only ever sees the SceneConfig built from it.
#include <cstdint>
#include <string>
#include <vector>

#include "silodem/engine/contact_params.h"

namespace silodem::studies {

// The material and the numerics: shared by the pour and every wall run.
struct ModelConfig {
  ContactParams contact;     // law, k_n, k_t, gamma_n, gamma_t, mu, mu_wall
  double dt = 1e-4;          // tau
  double skin = 0.3;         // d
  double max_overlap = 0.1;  // d: a run whose overlap exceeds this stops as numerically wrong
};

// How the initial packing is made (method P1 pour, physics.md).
struct PackingConfig {
  int n = 3000;                  // mobile grains
  double radius = 5;             // cylinder radius R, d
  double base_height = 2;        // rough base thickness, d
  uint64_t seed = 1;
  double pour_rate = 40;         // grains per tau at R = 5 d; scaled with the cross-section
  double insert_gap = 2;         // d between the estimated free surface and the insertion region
  double insert_height = 4;      // d, height of the insertion region
  double release_speed = 1;      // d/tau, downward
  double settle_threshold = 1e-8;  // mgd: kinetic energy per grain at quiescence
  double settle_max_time = 300;    // tau after the last insertion before failing
};

// What is measured in each snapshot and along each run.
struct MeasureConfig {
  double slab_thickness = 1;       // d, for sigma_zz(z)
  double series_interval = 1;      // tau between time-series samples
  int zeta_bins = 20;
  double dz_min_z = 10;            // d: displacement statistics only for grains starting above
  double dz_top_exclude = 5;       // d below z_0 excluded from displacement statistics
  double dz_bin = 0.25;            // d, histogram bin width of delta z
  double map_dr = 0.5, map_dz = 2; // d, bins of the (r, z) delta-z map
  double fit_top_exclude = 0;      // d of depth excluded at the top from the fits
  double fit_base_exclude = 3;     // d above the base excluded from the fits
};

// One family of wall movements: each speed starts from the same packing.
struct SweepConfig {
  std::vector<double> speeds;                // d/tau, signed (+ up)
  double move_distance = 2;                  // d; the wall moves |Delta z| at each speed...
  double move_time = 0;                      // tau; ...unless this is > 0: then for t_s at each
  std::vector<double> snapshot_distances;    // |Delta z| at which to snapshot while moving
  double relax_threshold = 1e-8;             // mgd per grain
  double relax_max_time = 100;               // tau
};

struct StudyConfig {
  std::string study = "upward-sweep";  // pour | upward-sweep | downward-sweep
  std::string preset = "quick";
  ModelConfig model;
  PackingConfig packing;
  MeasureConfig measure;
  SweepConfig sweep;
  int threads = 2;
  double checkpoint_interval = 120;  // s of wall time between checkpoints
  double progress_interval = 2;      // s between progress lines
};

}  // namespace silodem::studies
