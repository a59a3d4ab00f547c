#pragma once
// Typed configuration of every study. Filled from a preset, then a JSON file, then --set
// overrides (config_io.h); the engine only ever sees the SceneConfig built from it. Each member
// has its row in the table of config_fields.h (key, unit, range, help): a member added here
// is read, checked, written and documented once it has one.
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

// How the initial packing is made (method P1 pour, docs/physics.md).
struct PackingConfig {
  int n = 3000;                  // mobile grains
  double radius = 5;             // cylinder radius R, d
  double base_height = 2;        // rough base thickness, d
  uint64_t seed = 1;
  // Independent packings (seeds seed .. seed + replicas - 1), each run through every wall
  // program of the study; headline numbers are their mean and standard error.
  int replicas = 1;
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
  // Coarse-grained continuum fields (coarse_grain.h) of the packing, start, stop and relaxed
  // snapshots: the Gaussian's width (0: none) and the (r, z) grid's step.
  double cg_width = 1;             // d
  double cg_spacing = 0.5;         // d
  bool cg_moving = false;          // also the snapshots taken while the wall moves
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

// The `tradeoff` study (tradeoff.h): one small scene run over a grid of settings, one setting
// varied at a time from the base. Model, pour and measurement settings of the base come from
// the rest of the StudyConfig; its sweep section is not used.
struct TradeoffConfig {
  int n = 800;                     // mobile grains of the base scene
  double radius = 4;               // R, d
  double wall_speed = 0.1;         // d/tau, upward
  double move_distance = 0.5;      // d
  double settle_threshold = 1e-7;  // mgd per grain, for the packing and the relaxation
  double relax_max_time = 20;      // tau
  // The grids (the base value of each is added where missing). Empty: that sweep is skipped.
  // Up to 0.95 of the stability limit 2/omega_0 = 3.16e-3 tau at k_n = 2e5: where dt breaks.
  std::vector<double> dts{2e-5, 5e-5, 1e-4, 2e-4, 4.5e-4, 1e-3, 2e-3, 3e-3};
  std::vector<double> kns{2e5, 2e4, 2e3};
  std::vector<double> skins{0.1, 0.3, 0.6};
  std::vector<double> settle_thresholds{1e-5, 1e-6, 1e-7, 1e-8};
  std::vector<int> sizes{500, 800, 1500};
  std::vector<double> speeds{1, 0.3, 0.1, 0.03};
  // Runs per setting, each from its packing nudged by 1e-9 d with another random nudge (the
  // first un-nudged): the mean is compared, and the spread says how well the error is known.
  int replicas = 1;
  // Extra runs of the base setting from nudged packings, to measure the noise of one run when
  // replicas = 1 (with replicas > 1 the replicas of each setting measure it).
  int noise_replicas = 3;
  bool seed_replica = true;        // the base run from a pour with packing.seed + 1
  std::vector<double> tolerances{0.05, 0.01};  // relative errors recommendations are made for
};

struct StudyConfig {
  std::string study = "upward-sweep";  // pour | upward-sweep | downward-sweep | tradeoff
  std::string preset = "quick";
  ModelConfig model;
  PackingConfig packing;
  MeasureConfig measure;
  SweepConfig sweep;
  TradeoffConfig tradeoff;  // only for study "tradeoff" (and only then in its JSON)
  int threads = 2;
  // The most replicas in flight at once (replicaLanes() in study.h); the default caps nothing.
  int replicas_at_once = 100;
  double checkpoint_interval = 120;  // s of wall time between checkpoints
  double progress_interval = 2;      // s between progress lines
};

}  // namespace silodem::studies
