// Particle renders of a study: one per snapshot, and strips of several on one scale.
#include "study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "number_text.h"
#include "silodem/render/render_error.h"

namespace silodem::render::detail {

const ParticleTable* StudyFigures::particles(const Snapshot& s) {
  if (s.particlesFile.empty()) return nullptr;
  fs::path p = dir_ / s.particlesFile;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) p = dir_ / "snapshots" / fs::path(s.particlesFile).filename();
  auto it = tables_.find(p.string());
  if (it != tables_.end()) return it->second.size() ? &it->second : nullptr;
  try {
    ParticleTable t = readParticleCsv(p);
    if (t.skippedRows) note(p.filename().string() + ": skipped " + std::to_string(t.skippedRows) + " unreadable rows");
    it = tables_.emplace(p.string(), std::move(t)).first;
  } catch (const std::exception& e) {
    note("snapshot '" + s.label + "': " + e.what());
    it = tables_.emplace(p.string(), ParticleTable{}).first;
  }
  return it->second.size() ? &it->second : nullptr;
}

void StudyFigures::chooseBands() {
  bands_ = opt_.bands;
  if (bands_.empty()) {
    // One band at 10-25 % of the initial packing's mobile height, like the paper's 5..15 d.
    const Snapshot* first = result_.packings.empty() ? nullptr : &result_.packings.front().snapshot;
    if (!first)
      for (const WallRunResult& r : result_.runs)
        if (!r.snapshots.empty()) {
          first = &r.snapshots.front();
          break;
        }
    if (const ParticleTable* t = first ? particles(*first) : nullptr) {
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t i = 0; i < t->size(); ++i)
        if (!t->immobile[i] && std::isfinite(t->zInitial[i])) {
          lo = std::min(lo, t->zInitial[i]);
          hi = std::max(hi, t->zInitial[i]);
        }
      if (hi > lo) {
        const double h = hi - lo;
        const double step = h > 20 ? 1.0 : 0.5;  // round edges for a readable legend
        bands_.push_back({std::round((lo + 0.10 * h) / step) * step, std::round((lo + 0.25 * h) / step) * step});
      }
    }
  }
  for (const auto& [lo, hi] : bands_)
    bandNames_.push_back(fmt(lo) + sym(" \u2264 z\u2080 < ", " <= z0 < ") + fmt(hi) + " d");
}

void StudyFigures::findCylinderRadius() {
  // The config schema belongs to studies/; look for the usual names rather than depend on it.
  std::function<double(const json&, int)> search = [&](const json& j, int depth) -> double {
    if (!j.is_object() || depth > 4) return kNaN;
    for (const char* key : {"cylinder_radius", "silo_radius", "container_radius", "wall_radius"}) {
      auto it = j.find(key);
      if (it != j.end() && std::isfinite(number(*it))) return number(*it);
    }
    for (const auto& [k, v] : j.items()) {
      const double r = search(v, depth + 1);
      if (std::isfinite(r)) return r;
    }
    return kNaN;
  };
  // studies/ writes the silo radius as config.packing.radius.
  const json& packing = result_.config.is_object() && result_.config.contains("packing") ? result_.config["packing"] : json();
  cylinderRadius_ = packing.is_object() && packing.contains("radius") ? number(packing["radius"]) : kNaN;
  if (!(cylinderRadius_ > 0.0)) cylinderRadius_ = search(result_.config, 0);
}

ParticleSnapshot StudyFigures::particleSnapshot(const Snapshot& s, const ParticleTable& t) {
  ParticleSnapshot p;
  p.label = snapshotPanelLabel(s);
  p.x = t.x;
  p.y = t.y;
  p.z = t.z;
  p.radius = t.radius;
  p.category = categorize(t.zInitial, t.immobile, bands_);
  return p;
}

ParticleFigureOptions StudyFigures::particleOptions(const std::string& title) const {
  ParticleFigureOptions o;
  o.title = title;
  o.cylinderRadius = std::isfinite(cylinderRadius_) ? cylinderRadius_ : 0.0;
  o.bandNames = bandNames_;
  return o;
}

std::string StudyFigures::particleCaption(const std::string& what, std::size_t drawn, std::size_t total) const {
  std::string bands;
  for (std::size_t k = 0; k < bandNames_.size(); ++k)
    bands += (k ? ", " : "") + bandNames_[k];
  return what + " The packing is cut by the vertical plane y = 0 through the cylinder axis and seen from +y, "
         "so that its interior shows (" + std::to_string(drawn) + " of " + std::to_string(total) +
         " particles drawn). Blue: the fixed base; " +
         (bands.empty() ? std::string() : "green and on: particles whose initial height lies in " + bands + "; ") +
         "red: the other mobile particles; thin grey lines: the side wall.";
}

void StudyFigures::particleFigures(const std::vector<const Snapshot*>& snaps, const std::string& prefix,
                     const std::string& title, const std::string& stripTitle, const std::string& section) {
  if (!opt_.particles) return;
  std::vector<std::pair<const Snapshot*, const ParticleTable*>> loaded;
  for (const Snapshot* s : snaps)
    if (const ParticleTable* t = particles(*s)) loaded.push_back({s, t});
  if (loaded.empty()) {
    if (!snaps.empty()) note(title + ": no particle file could be read; no particle renders");
    return;
  }
  // One vertical range for the whole run, so that heights compare between the pictures.
  double zLo = INFINITY, zHi = -INFINITY;
  for (const auto& [s, t] : loaded)
    for (std::size_t i = 0; i < t->size(); ++i)
      if (std::isfinite(t->z[i]) && std::isfinite(t->radius[i])) {
        zLo = std::min(zLo, t->z[i] - t->radius[i]);
        zHi = std::max(zHi, t->z[i] + t->radius[i]);
      }
  for (const auto& [s, t] : loaded) {
    ParticleFigureOptions o =
        particleOptions(loaded.size() == 1 ? title : title + ": " + (s->label.empty() ? "snapshot" : s->label));
    o.zMin = zLo;
    o.zMax = zHi;
    const ParticleSnapshot ps = particleSnapshot(*s, *t);
    const std::size_t total = t->size();
    std::size_t drawn = 0;
    figure(prefix + "particles-" + slug(s->label) + ".png", section, "", [&](const fs::path& png) {
      drawn = renderParticles(ps, o, png, &gl()).drawn;
    });
    if (!report_.figures.empty() && report_.figures.back().caption.empty())
      report_.figures.back().caption = particleCaption(
          "Snapshot '" + s->label + "'" + (snapshotWhen(*s).empty() ? "" : " (" + snapshotWhen(*s) + ")") + ".",
          drawn, total);
  }
  if (opt_.strips && loaded.size() > 1) {
    std::vector<ParticleSnapshot> panels;
    std::string which;
    for (std::size_t idx : pickEvenly(loaded.size(), std::max<std::size_t>(opt_.maxStripPanels, 2))) {
      panels.push_back(particleSnapshot(*loaded[idx].first, *loaded[idx].second));
      which += (which.empty() ? "" : ", ") + loaded[idx].first->label;
    }
    ParticleFigureOptions o = particleOptions(stripTitle);
    o.zMin = zLo;
    o.zMax = zHi;
    std::size_t drawn = 0, total = 0;
    for (const auto& p : panels) total += p.x.size();
    figure(prefix + "strip.png", section, "", [&](const fs::path& png) {
      drawn = renderParticleStrip(panels, o, png, &gl()).drawn;
    });
    if (!report_.figures.empty() && report_.figures.back().caption.empty())
      report_.figures.back().caption =
          particleCaption("Snapshots side by side (" + which + "), on one vertical scale.", drawn, total);
  }
}

}  // namespace silodem::render::detail
