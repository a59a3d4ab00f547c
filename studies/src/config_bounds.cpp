// Resource bounds (config_bounds.h): every count a run will allocate or step through,
// estimated from the config alone, against a stated limit.
#include "silodem/studies/config_bounds.h"

#include "silodem/studies/coarse_grain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "config_text.h"
#include "silodem/studies/config_io.h"

namespace silodem::studies {

namespace {

using detail::limitDown;
using detail::limitUp;
using detail::num;
using detail::valueText;

constexpr double kGrainVolume = 3.14159265358979323846 / 6;

// What a scene is expected to reach, in d: generous estimates (a loose packing fraction of 0.5
// where the pour assumes 0.6), so a bound is never passed by a run that was let through.
struct Extent {
  double pileHeight;   // above the floor, base included
  double reachHeight;  // where grains are inserted during the pour
  double baseGrains;
};

Extent extentOf(int n, double radius, const PackingConfig& p) {
  Extent e;
  const double area = 3.14159265358979323846 * radius * radius;
  e.pileHeight = p.base_height + n * kGrainVolume / (0.5 * area) + 1;
  e.reachHeight = e.pileHeight + p.insert_gap + p.insert_height;
  // scenes.cpp fills 0.9 of the base layer's volume at one grain per pi/6 d^3.
  e.baseGrains = 0.9 * radius * radius * 6 * std::max(0.0, p.base_height - 1);
  return e;
}

std::string steps(double s) { return std::isfinite(s) ? limitDown(s) : "infinitely many"; }

// A phase of `time` tau at `dt`: at most kMaxPhaseSteps steps. `allowed` says what the field
// may be; the problem names the estimate and the bound.
void boundSteps(const std::string& field, const std::string& value, const std::string& allowed,
                const std::string& what, double time, double dt) {
  const double s = time / dt;
  if (s <= kMaxPhaseSteps) return;
  throw ConfigError(field, value, allowed,
                    what + " takes " + num(time) + " tau = " + steps(s) + " steps of model.dt = " + num(dt) +
                        " tau, beyond the bound of " + limitDown(kMaxPhaseSteps) +
                        " steps a phase (kMaxPhaseSteps, config_bounds.h); shorten it or raise model.dt");
}

// `extent` d cut into bins of `width` d: at most `maxBins`.
void boundBins(const std::string& field, double width, double extent, double maxBins, const std::string& what) {
  const double bins = extent / width;
  if (bins <= maxBins) return;
  throw ConfigError(field, valueText(width), ">= " + limitUp(extent / maxBins),
                    what + " of " + num(extent) + " d would need " + steps(bins) + " bins, beyond the bound of " +
                        limitDown(maxBins) + " (kMaxBins, config_bounds.h)");
}

void boundScene(const std::string& nField, int n, const std::string& rField, double radius, const PackingConfig& p) {
  const Extent e = extentOf(n, radius, p);
  if (n + e.baseGrains > kMaxParticles)
    throw ConfigError(rField, valueText(radius), "<= " + limitDown(std::sqrt(kMaxParticles / (5.4 * std::max(1.0, p.base_height - 1)))),
                      "the rough base would hold about " + limitDown(e.baseGrains) + " grains, with " + nField +
                          " = " + std::to_string(n) + " beyond the bound of " + limitDown(kMaxParticles) +
                          " grains (kMaxParticles, config_bounds.h)");
  const double volume = 4 * radius * radius * e.reachHeight;
  if (volume > kMaxVolume)
    throw ConfigError(rField, valueText(radius), "<= " + limitDown(std::sqrt(kMaxVolume / (4 * e.reachHeight))),
                      "the container up to the insertion region (" + num(e.reachHeight) + " d, from packing.base_height, " +
                          nField + ", packing.insert_gap and packing.insert_height) spans " + steps(volume) +
                          " d^3, beyond the bound of " + limitDown(kMaxVolume) + " d^3 (kMaxVolume, config_bounds.h)");
}

void boundPour(const StudyConfig& c) {
  const PackingConfig& p = c.packing;
  const double rate = p.pour_rate * (p.radius / 5.0) * (p.radius / 5.0);  // as pour.cpp scales it
  boundSteps("packing.pour_rate", valueText(p.pour_rate),
             ">= " + limitUp(p.n / (kMaxPhaseSteps * c.model.dt) / ((p.radius / 5.0) * (p.radius / 5.0))),
             "pouring packing.n = " + std::to_string(p.n) + " grains", p.n / rate, c.model.dt);
  boundSteps("packing.settle_max_time", valueText(p.settle_max_time), "<= " + limitDown(kMaxPhaseSteps * c.model.dt),
             "settling", p.settle_max_time, c.model.dt);
}

void boundSweep(const StudyConfig& c) {
  const SweepConfig& s = c.sweep;
  const double dt = c.model.dt;
  if (s.speeds.empty()) return;  // the pour study
  double vMax = 0, vMin = HUGE_VAL;
  size_t slowest = 0;
  for (size_t i = 0; i < s.speeds.size(); ++i) {
    vMax = std::max(vMax, std::fabs(s.speeds[i]));
    if (std::fabs(s.speeds[i]) < vMin) vMin = std::fabs(s.speeds[i]), slowest = i;
  }
  double longestMove = 0, longestTime = 0;
  if (s.move_time > 0) {
    boundSteps("sweep.move_time", valueText(s.move_time), "<= " + limitDown(kMaxPhaseSteps * dt), "the wall movement",
               s.move_time, dt);
    longestMove = vMax * s.move_time;
    longestTime = s.move_time;
  } else {
    // The slowest speed is to blame when it could not even move 1 d (or the whole distance,
    // if shorter) within the bound; else the distance is.
    const std::string slow = "sweep.speeds[" + std::to_string(slowest) + "]";
    if (std::min(s.move_distance, 1.0) / vMin / dt > kMaxPhaseSteps)
      boundSteps(slow, valueText(s.speeds[slowest]), "|v| >= " + limitUp(s.move_distance / (kMaxPhaseSteps * dt)),
                 "moving sweep.move_distance = " + num(s.move_distance) + " d at this speed", s.move_distance / vMin, dt);
    boundSteps("sweep.move_distance", valueText(s.move_distance), "<= " + limitDown(kMaxPhaseSteps * dt * vMin),
               "moving the wall at the slowest of sweep.speeds (" + slow + ")", s.move_distance / vMin, dt);
    longestMove = s.move_distance;
    longestTime = s.move_distance / vMin;
  }
  boundSteps("sweep.relax_max_time", valueText(s.relax_max_time), "<= " + limitDown(kMaxPhaseSteps * dt),
             "relaxing", s.relax_max_time, dt);
  const double samples = (longestTime + s.relax_max_time) / std::max(c.measure.series_interval, dt);
  if (samples > kMaxSeriesSamples)
    throw ConfigError("measure.series_interval", valueText(c.measure.series_interval),
                      ">= " + limitUp((longestTime + s.relax_max_time) / kMaxSeriesSamples),
                      "the longest run (" + num(longestTime + s.relax_max_time) + " tau) would keep " + steps(samples) +
                          " time-series samples, beyond the bound of " + limitDown(kMaxSeriesSamples) +
                          " (kMaxSeriesSamples, config_bounds.h)");
  if (s.snapshot_distances.size() > static_cast<size_t>(kMaxSnapshots))
    throw ConfigError("sweep.snapshot_distances", "[" + std::to_string(s.snapshot_distances.size()) + " distances]",
                      "at most " + std::to_string(kMaxSnapshots) + " distances (kMaxSnapshots, config_bounds.h)");
  // A distance no run reaches would be dropped from every run without a word.
  for (size_t i = 0; i < s.snapshot_distances.size(); ++i)
    if (!(s.snapshot_distances[i] < longestMove))
      throw ConfigError("sweep.snapshot_distances[" + std::to_string(i) + "]", valueText(s.snapshot_distances[i]),
                        "< " + num(longestMove) + " d, the longest wall movement of the sweep",
                        "no run moves the wall that far, so the snapshot would never be taken");
  // Displacements reach at most the pile height plus the wall's travel, either way.
  const Extent e = extentOf(c.packing.n, c.packing.radius, c.packing);
  boundBins("measure.dz_bin", c.measure.dz_bin, 2 * (e.pileHeight + longestMove), kMaxBins,
            "the delta-z histogram over displacements up to +-(pile height + wall travel)");
}

void boundMeasure(const StudyConfig& c) {
  const MeasureConfig& m = c.measure;
  const bool tradeoff = c.study == "tradeoff";
  const int n = tradeoff ? c.tradeoff.n : c.packing.n;
  const double radius = tradeoff ? c.tradeoff.radius : c.packing.radius;
  const Extent e = extentOf(n, radius, c.packing);
  boundBins("measure.slab_thickness", m.slab_thickness, e.reachHeight, kMaxBins, "the stress profile over the estimated height");
  boundBins("measure.map_dr", m.map_dr, radius, kMaxBins, "the (r, z) map over the radius");
  boundBins("measure.map_dz", m.map_dz, e.pileHeight, kMaxBins, "the (r, z) map over the estimated pile height");
  const double cells = std::ceil(radius / m.map_dr) * std::ceil(e.pileHeight / m.map_dz);
  if (cells > kMaxMapCells)
    throw ConfigError("measure.map_dz", valueText(m.map_dz),
                      ">= " + limitUp(e.pileHeight * std::ceil(radius / m.map_dr) / kMaxMapCells) + " (or a larger measure.map_dr)",
                      "the (r, z) map would have " + steps(cells) + " cells, beyond the bound of " + limitDown(kMaxMapCells) +
                          " (kMaxMapCells, config_bounds.h)");
}

void boundCoarseGraining(const StudyConfig& c) {
  const MeasureConfig& m = c.measure;
  if (!(m.cg_width > 0) || c.study == "tradeoff") return;  // the tradeoff coarse-grains nothing
  const Extent e = extentOf(c.packing.n, c.packing.radius, c.packing);
  const double radius = c.packing.radius;
  // A grid coarser than the kernel samples the field too sparsely to show it.
  if (m.cg_spacing > m.cg_width)
    throw ConfigError("measure.cg_spacing", valueText(m.cg_spacing),
                      "<= measure.cg_width (" + valueText(m.cg_width) + " d)",
                      "a grid coarser than the kernel's width undersamples the coarse-grained fields");
  // The grid reaches the cut-off beyond the wall, the floor and the top (coarse_grain.h).
  const double span = 2 * kCoarseGrainCutoffWidths * m.cg_width;
  const double nodes = std::ceil((radius + span / 2) / m.cg_spacing) * std::ceil((e.reachHeight + span) / m.cg_spacing);
  if (nodes > kMaxMapCells)
    throw ConfigError("measure.cg_spacing", valueText(m.cg_spacing),
                      ">= " + limitUp(m.cg_spacing * std::sqrt(nodes / kMaxMapCells)),
                      "the coarse-grained grid would have " + steps(nodes) + " nodes, beyond the bound of " +
                          limitDown(kMaxMapCells) + " (kMaxMapCells, config_bounds.h)");
}

void boundTradeoff(const StudyConfig& c) {
  const TradeoffConfig& t = c.tradeoff;
  int largest = t.n;
  for (int v : t.sizes) largest = std::max(largest, v);
  boundScene("tradeoff.sizes", largest, "tradeoff.radius", t.radius * std::cbrt(static_cast<double>(largest) / t.n),
             c.packing);
  double dtMin = c.model.dt, vMin = t.wall_speed;
  for (double dt : t.dts) dtMin = std::min(dtMin, dt);
  for (double kn : t.kns) dtMin = std::min(dtMin, c.model.dt * std::sqrt(c.model.contact.kn / kn));
  for (double v : t.speeds) vMin = std::min(vMin, v);
  boundSteps("tradeoff.move_distance", valueText(t.move_distance),
             "<= " + limitDown(kMaxPhaseSteps * dtMin * vMin), "moving the wall at the slowest speed and smallest dt",
             t.move_distance / vMin, dtMin);
  boundSteps("tradeoff.relax_max_time", valueText(t.relax_max_time), "<= " + limitDown(kMaxPhaseSteps * dtMin),
             "relaxing at the smallest dt of the grid", t.relax_max_time, dtMin);
}

}  // namespace

void validateResources(const StudyConfig& c) {
  boundScene("packing.n", c.packing.n, "packing.radius", c.packing.radius, c.packing);
  boundPour(c);
  boundMeasure(c);
  boundCoarseGraining(c);
  if (c.study == "tradeoff") boundTradeoff(c);
  else boundSweep(c);
}

}  // namespace silodem::studies
