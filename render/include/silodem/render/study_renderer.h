#pragma once
// Figures and report.html for one study result folder (studies/SCHEMA.md): reads
// <dir>/result.json and the snapshot CSVs, writes <dir>/figures/*.png and <dir>/report.html.
// Works on old runs: it needs nothing but the saved files.

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace silodem::render {

struct RenderStudyOptions {
  // Colour bands by initial height z_initial in [low, high) (d), as the paper's Fig. 1 does with
  // 5 <= z <= 15. Empty: one band from 10 % to 25 % of the initial packing's height.
  std::vector<std::pair<double, double>> bands;
  // Snapshots (by label) whose zeta histograms are drawn. Empty: start, stop and relaxed where
  // present, else every snapshot.
  std::vector<std::string> zetaSnapshots;
  bool particles = true;          // particle renders, one per snapshot (the slowest figures)
  bool strips = true;             // all snapshots of a run side by side
  std::size_t maxStripPanels = 6; // a strip of a longer run picks this many, first and last kept
  // Every snapshot as VTK XML files for ParaView beside its CSV (grains, contacts, container)
  // and a .pvd a run (render/src/paraview_files.h).
  bool paraview = true;
  bool report = true;             // report.html
  // The folder above keeps an index of its runs (output_index.h): the report links up to it.
  // Also linked, without this, where ../index.html exists.
  bool linkIndex = false;
  // Told about every piece skipped (missing data, a fit that failed, a figure that threw).
  std::function<void(const std::string&)> log;
};

// Returns the files written (figures, then report.html), in order. A figure that cannot be
// drawn is skipped and logged, not fatal. Throws RenderError only when <dir>/result.json is
// missing or is not JSON.
std::vector<std::filesystem::path> renderStudy(const std::filesystem::path& dir,
                                               const RenderStudyOptions& options = {});

}  // namespace silodem::render
