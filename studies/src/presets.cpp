// The known studies and their presets, as one table: listStudies() and presetConfig() read
// the same rows, so what `silodem list` prints is what a run gets.
#include <algorithm>
#include <string>
#include <vector>

#include "silodem/studies/config_io.h"
#include "silodem/studies/strict_json.h"

namespace silodem::studies {

namespace {

// A preset sets the shared part (packing, measurement, relaxation) and, per wall direction,
// the sweep (and what its travel asks of the measurement). Fields a preset leaves alone keep
// the StudyConfig defaults.
struct PresetRow {
  const char* name;
  const char* description;          // of the pour and the sweeps
  const char* tradeoffDescription;  // of the tradeoff grid
  void (*common)(StudyConfig&);
  void (*upward)(StudyConfig&);
  void (*downward)(StudyConfig&);
  void (*tradeoff)(TradeoffConfig&);
};

const PresetRow kPresets[] = {
    {"quick", "N = 3000 in R = 5 d, 2 replicas; up: 0.1 and 0.05 d/tau over 2 d, down: -0.05 d/tau over 0.5 d; about ten minutes on 2 cores",
     "N = 800 in R = 4 d, wall up 0.5 d at 0.1 d/tau; dt, k_n, skin, settling, N, v_s grids, 3 replicas each; about half an hour on 2 cores",
     [](StudyConfig& c) {
       c.packing.n = 3000;
       c.packing.radius = 5;
       // Sized so that `silodem` (pour once, both sweeps) takes about ten minutes on 2 cores;
       // after a fast move the last 1e-8 of kinetic energy can take tens of tau to drain, so
       // quick relaxations stop at 1e-7 mgd per grain (the packing still starts at 1e-8).
       c.sweep.relax_threshold = 1e-7;
       c.sweep.relax_max_time = 30;
       // Two packings, so that every headline number has a standard error (the scatter between
       // packings is 5 to 10 %); the tradeoff has replicas of its own (tradeoff.replicas).
       if (c.study != "tradeoff") c.packing.replicas = 2;
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       s.speeds = {0.1, 0.05};
       s.move_distance = 2;
       s.snapshot_distances = {0.3, 1.0, 1.6};
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       // Moving down, the wall's friction drags wall grains into the wedges between the wall
       // and the immobile base, where forces can grow without bound (a self-locking wedge:
       // the paper's growth of the base stress). In this narrow silo one such wedge passed
       // the 0.1 d overlap bound after 0.65 d of wall travel; 0.5 d stays clear of it.
       s.speeds = {-0.05};
       s.move_distance = 0.5;
       s.snapshot_distances = {0.25};
       // The default 0.25 d bins would draw 0.5 d of travel in two or three bars.
       c.measure.dz_bin = 0.025;
     },
     [](TradeoffConfig& t) {
       // The TradeoffConfig defaults are the quick grid; three replicas a setting give each
       // error an uncertainty of its own (one run of this pile scatters by 5-20 %).
       t.replicas = 3;
     }},
    {"paper",
     "the paper's N = 50000 in R = 10 d and its five wall speeds, t_s = 1000 tau; down at |v_s| >= 1e-3 d/tau, "
     "that is 1 to 100 d of travel, past the 0.71 d where the paper-geometry pile passed model.max_overlap",
     "the quick grid on N = 6400 in R = 8 d, sizes 3200 to 12800, 4 replicas each; many hours",
     [](StudyConfig& c) {
       c.packing.n = 50000;
       c.packing.radius = 10;
       // pour_rate stays the per-(R = 5 d) rate: the runner scales it with the cross-section.
       c.packing.settle_max_time = 1000;
       c.sweep.relax_max_time = 200;
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       s.speeds = {0.1, 0.01, 1e-3, 1e-4, 1e-5};
       s.move_time = 1000;
       s.snapshot_distances = {0.3, 1, 1.6, 7};
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       s.speeds = {-0.1, -1e-2, -1e-3, -1e-4, -1e-5};
       s.move_time = 1000;
       s.snapshot_distances = {0.1, 1, 10};
     },
     [](TradeoffConfig& t) {
       // The quick grid on a scene twice as wide, with replicas enough to resolve 5 %.
       t.n = 6400;
       t.radius = 8;
       t.sizes = {3200, 6400, 12800};
       t.replicas = 4;
     }},
    {"tiny", "N = 400 in R = 3 d, one short fast move, loose settling; for CI end-to-end tests",
     "N = 300 in R = 3 d, two values a sweep, 2 replicas, loose settling; for CI end-to-end tests",
     [](StudyConfig& c) {
       c.packing.n = 400;
       c.packing.radius = 3;
       c.packing.pour_rate = 40;
       // Loose thresholds: a tiny pile need not reach the paper's quiescence to exercise the
       // whole pipeline.
       c.packing.settle_threshold = 1e-6;
       c.packing.settle_max_time = 100;
       c.sweep.relax_threshold = 1e-6;
       c.sweep.relax_max_time = 20;
       // The pile is only ~15 d tall: shrink the excluded regions so something is measured.
       c.measure.dz_min_z = 3;
       c.measure.dz_top_exclude = 2;
       c.measure.fit_base_exclude = 2;
       c.measure.series_interval = 0.5;
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       s.speeds = {0.1};
       s.move_distance = 0.5;
       s.snapshot_distances = {0.25};
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       s.speeds = {-0.1};
       s.move_distance = 0.5;
       s.snapshot_distances = {0.25};
     },
     [](TradeoffConfig& t) {
       // Two values a sweep, cheap ones: enough to exercise every sweep end to end.
       t.n = 300;
       t.radius = 3;
       t.move_distance = 0.2;
       t.settle_threshold = 1e-6;
       t.relax_max_time = 5;
       t.dts = {1e-4, 2e-4};
       t.kns = {2e5, 2e4};
       t.skins = {0.3, 0.6};
       t.settle_thresholds = {1e-5, 1e-6};
       t.sizes = {300, 400};
       t.speeds = {0.3, 0.1};
       t.replicas = 2;
       t.noise_replicas = 1;
       t.seed_replica = false;
     }},
    {"paper-geometry",
     "the paper's N = 50000 in R = 10 d, one replica, its fast walls only: up 0.1 and 0.01 d/tau over 2 d, down -0.1 "
     "and -0.01 d/tau over 0.1 d; hours on 2 cores",
     "the quick grid (this preset is the paper's scene for the wall studies)",
     [](StudyConfig& c) {
       c.packing.n = 50000;
       c.packing.radius = 10;
       c.packing.replicas = 1;
       c.packing.settle_max_time = 1000;
       // As quick: the last 1e-8 of kinetic energy after a fast move can take tens of tau to
       // drain, so relaxations stop at 1e-7 mgd per grain (the packing still starts at 1e-8).
       c.sweep.relax_threshold = 1e-7;
       c.sweep.relax_max_time = 30;
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       s.speeds = {0.1, 0.01};
       s.move_distance = 2;
       s.snapshot_distances = {0.3, 1.0, 1.6};
     },
     [](StudyConfig& c) {
       SweepConfig& s = c.sweep;
       // The paper's own downward travel (its Fig. 7). Over 2 d the wall presses this tall pile
       // into the base until, at 0.71 d (measured at -0.1 d/tau), an overlap passes
       // model.max_overlap: the run stops there, outside what a linear spring describes.
       s.speeds = {-0.1, -0.01};
       s.move_distance = 0.1;
       s.snapshot_distances = {0.01, 0.03};
       // 20 bins over the travel: the default 0.25 d bins put every grain in one.
       c.measure.dz_bin = 0.005;
       // At -0.1 d/tau the travel takes 1 tau: samples every 0.1 tau resolve it (the default
       // 1 tau drew it as one straight line), and the relaxation is checked as often.
       c.measure.series_interval = 0.1;
     },
     [](TradeoffConfig& t) { t.replicas = 3; }},
};

enum class Direction { None, Up, Down, Grid };

struct StudyRow {
  const char* name;
  const char* description;
  Direction direction;
};

const StudyRow kStudies[] = {
    {"pour", "make the initial packing (steady pour, method P1), let it settle, save it",
     Direction::None},
    {"upward-sweep",
     "from one poured packing, move the side wall up at each speed, stop, relax, measure",
     Direction::Up},
    {"downward-sweep",
     "from one poured packing, move the side wall down at each speed, stop, relax, measure",
     Direction::Down},
    {"tradeoff",
     "one small scene over a grid of dt, k_n, skin, settling, size and wall speed: cost against "
     "the error of the headline results, with replicas for the noise",
     Direction::Grid},
};

template <class Rows>
std::string namesOf(const Rows& rows) {
  std::string s;
  for (const auto& r : rows) s += (s.empty() ? "" : ", ") + std::string(r.name);
  return "one of " + s;
}

}  // namespace

std::vector<StudyInfo> listStudies() {
  std::vector<StudyInfo> out;
  for (const StudyRow& s : kStudies) {
    StudyInfo info{s.name, s.description, {}, kDefaultPreset};
    for (const PresetRow& p : kPresets)
      info.presets.push_back({p.name, s.direction == Direction::Grid ? p.tradeoffDescription : p.description});
    out.push_back(std::move(info));
  }
  return out;
}

StudyConfig presetConfig(const std::string& study, const std::string& preset) {
  const auto* s = std::find_if(std::begin(kStudies), std::end(kStudies),
                               [&](const StudyRow& r) { return study == r.name; });
  if (s == std::end(kStudies))
    throw ConfigError("study", jsonText(study), namesOf(kStudies),
                      "unknown study");
  const auto* p = std::find_if(std::begin(kPresets), std::end(kPresets),
                               [&](const PresetRow& r) { return preset == r.name; });
  if (p == std::end(kPresets))
    throw ConfigError("preset", jsonText(preset), namesOf(kPresets),
                      "unknown preset of " + study);

  StudyConfig c;
  c.study = study;
  c.preset = preset;
  p->common(c);
  // A pour moves no wall: its sweep keeps the (empty) defaults.
  if (s->direction == Direction::Up) p->upward(c);
  if (s->direction == Direction::Down) p->downward(c);
  if (s->direction == Direction::Grid) p->tradeoff(c.tradeoff);
  return c;
}

}  // namespace silodem::studies
