#pragma once
// Internal: the figures of one pour or sweep study folder, drawn from its typed result
// (silodem/studies/results/study_result.h). One object per folder; its methods are spread
// over one file per figure family:
//   study_renderer.cpp          the session: which figures, in which order
//   study_particle_figures.cpp  particle renders and strips (the paper's Fig. 1)
//   study_stress_figures.cpp    stress profiles with their fits, friction mobilisation
//   study_series_figures.cpp    time series and displacement statistics of a run
//   study_sweep_figures.cpp     headline numbers against the wall speed
//   study_field_figures.cpp     coarse-grained fields as (r, z) maps
//   study_paraview_files.cpp    the snapshots as VTK XML files for ParaView (paraview_files.h)
//   study_report.cpp            report.html
// Render draws what the result says: fits, the best fit and the headline numbers come from
// studies/, never computed here.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "figure_book.h"
#include "report_html.h"
#include "silodem/render/colour.h"
#include "silodem/render/image_map_figure.h"
#include "silodem/render/line_plot_figure.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/particle_figure.h"
#include "silodem/render/study_renderer.h"
#include "snapshot_csv.h"
#include "study_result.h"
#include "text_style.h"

namespace silodem::render::detail {

namespace fs = std::filesystem;
using nlohmann::json;
using studies::DisplacementResult;
using studies::FitResult;
using studies::RunSummary;
using studies::SeriesResult;
using studies::SnapshotResult;
using studies::WallRunResult;
using Snapshot = studies::SnapshotResult;

// ---- small text and layout helpers (study_figure_text.cpp) ----

// "0.412 \u00b1 0.009" with a standard error, the value alone without one (NaN).
std::string meanText(double mean, double sem);
inline std::string meanText(const studies::ReplicaStat& s) { return meanText(s.mean, s.sem); }

std::string signedFmt(double v);

// File-name safe: letters, digits, '-', '_', '.'; '+' becomes 'p' so that signs survive.
std::string slug(const std::string& s);

// The section of the figures over all wall speeds (shown first on the page).
inline const std::string kSweepSection = "Wall-speed sweep";

inline const std::string kTau = sym("\u03c4", "tau");
inline const std::string kSigmaZZ = sym("\u03c3_zz", "sigma_zz");
inline const std::string kDeltaZ = sym("\u03b4z", "delta z");
inline const std::string kArrow = sym(" \u2192 ", " -> ");
inline const std::string kKappa = sym("\u03ba", "kappa");
inline const std::string kStressUnit = sym("mg/d\u00b2", "mg/d^2");

// "t = 500 tau, wall +5 d", or empty when the snapshot has neither.
std::string snapshotWhen(const Snapshot& s);

// Which grains a displacement statistic covers, in words.
std::string describeSelection(const DisplacementResult& d);

std::string snapshotPanelLabel(const Snapshot& s);

// Evenly spread indices 0..n-1, at most k of them, first and last kept.
std::vector<std::size_t> pickEvenly(std::size_t n, std::size_t k);

// Time-ordered curves: distinct palette colours while they last, then a dark-to-light ramp.
Rgb orderedColour(std::size_t i, std::size_t n);

std::vector<double> asDoubles(const std::vector<int64_t>& counts);

bool anyFinitePoint(const std::vector<Curve>& curves);

class StudyFigures : private FigureBook {
 public:
  StudyFigures(const fs::path& dir, const RenderStudyOptions& opt)
      : FigureBook(dir / "figures", opt.log), dir_(dir), opt_(opt) {}

  std::vector<fs::path> run(const json& result);
 private:


  // ---- particles ----

  const ParticleTable* particles(const Snapshot& s);

  void chooseBands();

  void findCylinderRadius();

  ParticleSnapshot particleSnapshot(const Snapshot& s, const ParticleTable& t);

  ParticleFigureOptions particleOptions(const std::string& title) const;

  std::string particleCaption(const std::string& what, std::size_t drawn, std::size_t total) const;

  void particleFigures(const std::vector<const Snapshot*>& snaps, const std::string& prefix,
                       const std::string& title, const std::string& stripTitle, const std::string& section);

  // ---- stress profiles ----

  static double surfaceHeight(const Snapshot& s);

  enum class FitForm { Janssen, VanelClement, Reversed };

  static const char* fitName(FitForm form);

  // A fit curve on the snapshot's depth axis: the fit's own z0 may differ from the height.
  static Curve fitCurve(const FitResult& f, FitForm form, double z0, double maxDepth, const Rgb& colour);

  static std::string fitText(const FitResult& f, FitForm form);

  // The reversed form is drawn only where the result names it the best fit (after a downward
  // wall movement); elsewhere it is a poor fit nobody asked to see.
  static bool drawn(const Snapshot& s, FitForm form);

  void stressFigure(const std::vector<const Snapshot*>& all, const std::string& file, const std::string& title,
                    const std::string& section);

  // ---- contact mobilisation ----

  static bool hasZeta(const Snapshot& s);

  void zetaFigure(const Snapshot& s, const std::string& file, const std::string& title, const std::string& section);

  // ---- figure groups ----

  void packingFigures(const Snapshot& s);

  void runFigures(const WallRunResult& r, std::size_t index);

  // The series as two curves, wall moving and relaxation, when the phases are known (the
  // relaxation shares its first point with the end of the movement, so the curves join).
  static std::vector<Curve> byPhase(const SeriesResult& se, const std::vector<double>& x, const std::vector<double>& y);

  void seriesFigures(const WallRunResult& r, const std::string& prefix, const std::string& name, const std::string& section);

  void displacementFigures(const DisplacementResult& d, const std::string& prefix, const std::string& name,
                           const std::string& section);

  void sweepFigures();

  // ---- coarse-grained fields ----

  void fieldFigures(const WallRunResult& r, const std::string& prefix, const std::string& name, const std::string& section);
  void fieldMap(const Snapshot& s, const studies::CoarseGrainedResult::Field& f, const std::string& file,
                const std::string& title, const std::string& bar, MapColours colours, const std::string& caption,
                const std::string& section);
  // Apparent mass and saturation stress against the wall distance, mean and band per speed.
  void bandFigures();

  // ---- ParaView files ----

  // Every replica's packing and runs: a .vtp of grains, contacts and container a snapshot, and a
  // .pvd a run.
  void paraviewFiles();
  // The files of one snapshot (grains, contacts, container, fields) by part, names relative to
  // snapshots/ ("" for a part it lacks); empty when none could be written.
  std::vector<std::string> snapshotVtk(const Snapshot& s, const std::map<int64_t, double>* startZ,
                                       const std::map<int64_t, double>* stopZ);

  // ---- report ----

  std::vector<std::string> summarySentences() const;
  static std::vector<std::vector<std::string>> initialRows(const studies::InitialSummary& s);

  void writeTheReport();

  fs::path dir_;
  const RenderStudyOptions& opt_;
  studies::StudyResult result_;
  std::map<std::string, ParticleTable> tables_;
  std::vector<std::pair<double, double>> bands_;
  std::vector<std::string> bandNames_;
  double cylinderRadius_ = kNaN;
  std::vector<std::string> paraviewCollections_;  // the .pvd files written, relative to the folder
};

}  // namespace silodem::render::detail
