// The coarse-grained fields of a run as (r, z) maps: the vertical stress before the wall moves,
// where the movement added or removed it (at the stop and after relaxing), and the friction
// mobilisation at the stop; and the packing's vertical stress.
#include <algorithm>
#include <cmath>

#include "number_text.h"
#include "silodem/render/image_map_figure.h"
#include "study_figures.h"

namespace silodem::render::detail {

namespace {

using Field = studies::CoarseGrainedResult::Field;

// The part of the grid inside the silo and the pile: r below the wall, z from just under the
// base's top to just over the surface. Nodes are uniform, so the edges lie halfway between them.
struct Window {
  std::size_t k1 = 0, l0 = 0, l1 = 0;  // columns [0, k1), rows [l0, l1)
};

Window windowOf(const studies::CoarseGrainedResult& c, double radius, double zLow, double zHigh) {
  Window w;
  while (w.k1 < c.r.size() && c.r[w.k1] < radius) ++w.k1;
  while (w.l0 < c.z.size() && c.z[w.l0] < zLow) ++w.l0;
  w.l1 = w.l0;
  while (w.l1 < c.z.size() && c.z[w.l1] <= zHigh) ++w.l1;
  return w;
}

GridMap mapOf(const studies::CoarseGrainedResult& c, const Window& w, const Field& f) {
  GridMap m;
  const double h = c.r.size() > 1 ? c.r[1] - c.r[0] : 1.0;
  for (std::size_t k = 0; k <= w.k1; ++k) m.xEdges.push_back(k == 0 ? 0.0 : c.r[k - 1] + h / 2);
  for (std::size_t l = w.l0; l <= w.l1; ++l) m.yEdges.push_back(l == w.l0 ? c.z[l] - h / 2 : c.z[l - 1] + h / 2);
  for (std::size_t l = w.l0; l < w.l1; ++l)
    m.values.emplace_back(f[l].begin(), f[l].begin() + static_cast<std::ptrdiff_t>(w.k1));
  return m;
}

// b - a node by node where both grids have the node (the same origin and step; the top rows of
// two snapshots can differ by one as the pile moves), NaN elsewhere.
Field difference(const studies::CoarseGrainedResult& a, const Field& fa, const studies::CoarseGrainedResult& b,
                 const Field& fb) {
  Field out(b.z.size(), std::vector<double>(b.r.size(), std::nan("")));
  for (std::size_t l = 0; l < b.z.size(); ++l) {
    const auto it = std::lower_bound(a.z.begin(), a.z.end(), b.z[l] - 1e-9);
    if (it == a.z.end() || std::fabs(*it - b.z[l]) > 1e-9) continue;
    const std::size_t la = static_cast<std::size_t>(it - a.z.begin());
    for (std::size_t k = 0; k < b.r.size() && k < a.r.size(); ++k) out[l][k] = fb[l][k] - fa[la][k];
  }
  return out;
}

}  // namespace

void StudyFigures::fieldMap(const Snapshot& s, const Field& f, const std::string& file, const std::string& title,
                            const std::string& bar, MapColours colours, const std::string& caption,
                            const std::string& section) {
  const studies::CoarseGrainedResult& c = s.coarseGrained;
  const double radius = std::isfinite(cylinderRadius_) ? cylinderRadius_ : c.r.back();
  const double low = std::isfinite(s.baseTop) ? s.baseTop - 1.0 : c.z.front();
  const double high = std::isfinite(s.height) ? s.height + 1.0 : c.z.back();
  const Window w = windowOf(c, radius, low, high);
  if (w.k1 == 0 || w.l1 == w.l0) {
    note(file + " not drawn: the coarse-grained grid has no node inside the wall and the pile");
    return;
  }
  const GridMap m = mapOf(c, w, f);
  ImageMapOptions o;
  o.frame.title = title;
  o.frame.xLabel = "r (d)";
  o.frame.yLabel = "z (d)";
  o.colourBarLabel = bar;
  o.colours = colours;
  figure(file, section,
         caption + " Coarse-grained with a Gaussian of width w = " + fmt(c.width) + " d on an (r, z) grid of " +
             fmt(c.r.size() > 1 ? c.r[1] - c.r[0] : 0.0) + " d, averaged around the axis (docs/physics.md); shown " +
             "inside the wall, from 1 d under the base's top to 1 d over the surface.",
         [&](const fs::path& png) { renderImageMap(m, o, png, &gl()); });
}

void StudyFigures::fieldFigures(const WallRunResult& r, const std::string& prefix, const std::string& name,
                                const std::string& section) {
  const Snapshot *start = nullptr, *stop = nullptr;
  for (const Snapshot& s : r.snapshots) {
    if (s.coarseGrained.empty()) continue;
    if (s.label == "start") start = &s;
    if (s.label == "stop") stop = &s;
  }
  if (!start) return;  // not coarse-grained (measure.cg_width = 0, or an older result)
  const std::string stressBar = kSigmaZZ + " (" + kStressUnit + ")";
  fieldMap(*start, start->coarseGrained.sigmaZZ, prefix + "cg-szz-start.png", "Vertical stress before the wall moves, " + name,
           stressBar, MapColours::Sequential, "The vertical stress " + kSigmaZZ + " in the packing before the wall moves.",
           section);
  // Every coarse-grained snapshot after the start: the moving ones where measure.cg_moving asked
  // for them, then the stop and the relaxed packing.
  std::vector<const Snapshot*> later;
  for (const Snapshot& s : r.snapshots)
    if (&s != start && !s.coarseGrained.empty()) later.push_back(&s);
  for (const Snapshot* s : later) {
    const Field d = difference(start->coarseGrained, start->coarseGrained.sigmaZZ, s->coarseGrained, s->coarseGrained.sigmaZZ);
    // Drawn on the later snapshot's grid.
    fieldMap(*s, d, prefix + "cg-dszz-" + s->label + ".png",
             "Change of vertical stress, start " + kArrow + " " + s->label + ", " + name, "change of " + stressBar,
             MapColours::Diverging,
             "Where the wall movement added (red) or removed (blue) vertical stress: " + kSigmaZZ + " " +
                 (s->label == "stop"      ? std::string("when the wall stops")
                  : s->label == "relaxed" ? std::string("at the end of the relaxation")
                                          : "after " + fmt(std::fabs(s->wallDistance)) + " d of wall travel") +
                 " less " + kSigmaZZ + " before the wall moved, node by node (symmetric colour scale).",
             section);
  }
  if (stop)
    fieldMap(*stop, stop->coarseGrained.zeta, prefix + "cg-zeta-stop.png", "Friction mobilisation at the stop, " + name,
             "zeta = F_t / (mu F_n)", MapColours::Sequential,
             "The mean mobilisation of friction zeta of the contacts around each node when the wall stops (1: at the "
             "Coulomb limit); grey: no contacts near the node.",
             section);
}

}  // namespace silodem::render::detail
