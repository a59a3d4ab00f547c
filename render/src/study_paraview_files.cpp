// The snapshots of a study as VTK XML files for ParaView: grains, contacts and the container a
// snapshot, and a .pvd a run that plays it in time order.
#include <algorithm>
#include <cmath>

#include "paraview_files.h"
#include "silodem/render/particle_figure.h"
#include "silodem/render/render_error.h"
#include "study_figures.h"

namespace silodem::render::detail {

namespace {

std::map<int64_t, double> heightsById(const ParticleTable& t) {
  std::map<int64_t, double> z;
  for (std::size_t i = 0; i < t.size(); ++i) z[t.id[i]] = t.z[i];
  return z;
}

std::vector<double> dzSince(const ParticleTable& t, const std::map<int64_t, double>* from) {
  std::vector<double> dz;
  if (!from) return dz;
  dz.resize(t.size(), kNaN);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (const auto it = from->find(t.id[i]); it != from->end()) dz[i] = t.z[i] - it->second;
  return dz;
}

// The particle file of a snapshot: as the result names it, else under snapshots/ by its name.
// A name that leaves the folder (absolute, or with "..") is taken by its file name only: the
// files written beside it must stay in the run folder.
fs::path csvOf(const fs::path& dir, const Snapshot& s) {
  const fs::path named(s.particlesFile);
  bool leaves = named.is_absolute();
  for (const fs::path& part : named) leaves = leaves || part == "..";
  fs::path p = dir / named;
  std::error_code ec;
  if (leaves || !fs::is_regular_file(p, ec)) p = dir / "snapshots" / named.filename();
  return p;
}

}  // namespace

std::vector<std::string> StudyFigures::snapshotVtk(const Snapshot& s, const std::map<int64_t, double>* startZ,
                                                   const std::map<int64_t, double>* stopZ) {
  if (s.particlesFile.empty()) return {};
  const fs::path csv = csvOf(dir_, s);
  const fs::path folder = csv.parent_path();
  const std::string stem = csv.stem().string();
  std::vector<std::string> files;
  try {
    const ParticleTable t = readParticleCsv(csv);
    if (t.size() == 0) throw RenderError("no particles");
    ParticleVtkData d{&t, categorize(t.zInitial, t.immobile, bands_), dzSince(t, startZ), dzSince(t, stopZ)};
    writeParticleVtp(d, folder / (stem + ".vtp"));
    files.push_back(stem + ".vtp");
    written_.push_back(folder / files.back());

    const fs::path contacts = studies::contactCsvPath(csv.string());
    std::error_code ec;
    if (fs::is_regular_file(contacts, ec)) {
      writeContactVtp(readContactCsv(contacts), folder / (stem + "_contacts.vtp"));
      files.push_back(stem + "_contacts.vtp");
      written_.push_back(folder / files.back());
    } else {
      files.push_back("");
    }

    ContainerShape shape;
    shape.radius = std::isfinite(cylinderRadius_) ? cylinderRadius_ : 0.0;
    shape.floorZ = kNaN;
    double top = -1e300;
    for (std::size_t i = 0; i < t.size(); ++i) {
      shape.floorZ = std::isfinite(shape.floorZ) ? std::min(shape.floorZ, t.z[i] - t.radius[i]) : t.z[i] - t.radius[i];
      top = std::max(top, t.z[i] + t.radius[i]);
    }
    shape.top = top + 2.0;  // a little above the pile, as a silo is
    shape.wallDistance = std::isfinite(s.wallDistance) ? s.wallDistance : 0.0;
    if (shape.radius > 0) {
      writeContainerVtp(shape, folder / (stem + "_container.vtp"));
      files.push_back(stem + "_container.vtp");
      written_.push_back(folder / files.back());
    } else {
      files.push_back("");
    }
    if (!s.coarseGrained.empty()) {
      writeFieldsVti(s.coarseGrained, folder / (stem + "_fields.vti"));
      files.push_back(stem + "_fields.vti");
      written_.push_back(folder / files.back());
    }
  } catch (const std::exception& e) {
    note("ParaView files of snapshot '" + s.label + "' (" + stem + ") not written: " + e.what());
    return {};
  }
  return files;
}

void StudyFigures::paraviewFiles() {
  for (const studies::PackingResult& p : result_.packings) snapshotVtk(p.snapshot, nullptr, nullptr);
  for (const WallRunResult& run : result_.runs) {
    // delta-z since the start and since the stop, by grain id.
    std::map<int64_t, double> startZ, stopZ;
    bool hasStart = false, hasStop = false;
    for (const Snapshot& s : run.snapshots) {
      if (s.label != "start" && s.label != "stop") continue;
      try {
        (s.label == "start" ? startZ : stopZ) = heightsById(readParticleCsv(csvOf(dir_, s)));
        (s.label == "start" ? hasStart : hasStop) = true;
      } catch (const std::exception&) {
        // told once, below, when its own files are written
      }
    }
    std::vector<PvdEntry> entries;
    fs::path folder;
    std::string collection;
    for (const Snapshot& s : run.snapshots) {
      const std::vector<std::string> files = snapshotVtk(s, hasStart ? &startZ : nullptr, hasStop ? &stopZ : nullptr);
      if (files.empty()) continue;
      folder = csvOf(dir_, s).parent_path();
      if (collection.empty()) {
        // "replica1-run0_start" -> "replica1-run0": the run's files share the part before the label.
        const std::string stem = csvOf(dir_, s).stem().string();
        const std::size_t cut = stem.rfind('_');
        collection = (cut == std::string::npos ? run.tag : stem.substr(0, cut)) + ".pvd";
      }
      const double t = std::isfinite(s.time) ? s.time : static_cast<double>(entries.size());
      for (std::size_t part = 0; part < files.size(); ++part)
        if (!files[part].empty()) entries.push_back({t, static_cast<int>(part), files[part]});
    }
    if (entries.empty()) continue;
    try {
      writePvd(entries, folder / collection);
      written_.push_back(folder / collection);
      paraviewCollections_.push_back(fs::relative(folder / collection, dir_).generic_string());
    } catch (const std::exception& e) {
      note(collection + " not written: " + e.what());
    }
  }
}

}  // namespace silodem::render::detail
