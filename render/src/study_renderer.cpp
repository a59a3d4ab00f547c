#include "silodem/render/study_renderer.h"

#include "study_figures.h"
#include "silodem/render/render_error.h"
#include "tradeoff_study.h"

namespace silodem::render {

namespace detail {

std::vector<fs::path> StudyFigures::run(const json& result) {
  result_ = studyResultFrom(result, dir_ / "result.json");
  std::error_code ec;
  fs::create_directories(figures_, ec);
  if (ec) throw RenderError("cannot create " + figures_.string() + ": " + ec.message());
  chooseBands();
  findCylinderRadius();

  // Particle renders, profiles and maps are per replica: replica 0's are drawn.
  if (!result_.packings.empty()) packingFigures(result_.packings.front().snapshot);
  const std::vector<const WallRunResult*> first = result_.runsOf(0);
  for (std::size_t i = 0; i < first.size(); ++i) runFigures(*first[i], i);
  sweepFigures();
  if (opt_.paraview) paraviewFiles();
  if (result_.runs.empty() && result_.study != "pour") note("the result has no runs");
  if (opt_.report) writeTheReport();
  return written_;
}

void StudyFigures::packingFigures(const Snapshot& s) {
  const std::string section = "Initial packing";
  particleFigures({&s}, "packing-", "Initial packing", "Initial packing", section);
  stressFigure({&s}, "packing-stress.png", "Vertical stress, initial packing", section);
  if (!s.coarseGrained.empty())
    fieldMap(s, s.coarseGrained.sigmaZZ, "packing-cg-szz.png", "Vertical stress, initial packing",
             kSigmaZZ + " (" + kStressUnit + ")", MapColours::Sequential,
             "The vertical stress " + kSigmaZZ + " of the poured packing as a field.", section);
  if (hasZeta(s)) zetaFigure(s, "packing-zeta.png", "Friction mobilisation, initial packing", section);
}

void StudyFigures::runFigures(const WallRunResult& r, std::size_t index) {
  const std::string name = r.label.empty() ? "run " + std::to_string(index + 1) : r.label;
  const std::string prefix = "run" + std::to_string(index) + "-" + slug(r.label) + "-";
  const std::string section = "Run " + name;
  std::vector<const Snapshot*> snaps;
  for (const Snapshot& s : r.snapshots) snaps.push_back(&s);

  particleFigures(snaps, prefix, name, "Packing during and after the wall movement, " + name, section);
  stressFigure(snaps, prefix + "stress.png", "Vertical stress, " + name, section);
  seriesFigures(r, prefix, name, section);
  for (const DisplacementResult& d : r.displacements) displacementFigures(d, prefix, name, section);
  fieldFigures(r, prefix, name, section);

  std::vector<std::string> wanted = opt_.zetaSnapshots;
  if (wanted.empty()) {
    for (const char* l : {"start", "stop", "relaxed"})
      for (const Snapshot& s : r.snapshots)
        if (s.label == l && hasZeta(s)) wanted.push_back(l);
    if (wanted.empty())
      for (const Snapshot& s : r.snapshots)
        if (hasZeta(s)) wanted.push_back(s.label);
  }
  for (const std::string& label : wanted)
    for (const Snapshot& s : r.snapshots)
      if (s.label == label)
        zetaFigure(s, prefix + "zeta-" + slug(label) + ".png", "Friction mobilisation, " + name + ", " + label, section);
}

}  // namespace detail

std::vector<std::filesystem::path> renderStudy(const std::filesystem::path& dir, const RenderStudyOptions& options) {
  const nlohmann::json result = detail::readResultJson(dir / "result.json");
  // The tradeoff study has no snapshots or wall runs of its own kind: its figure is a different one.
  if (detail::text(detail::member(result, "study")) == "tradeoff")
    return detail::renderTradeoffStudy(dir, result, options);
  detail::StudyFigures figures(dir, options);
  return figures.run(result);
}

}  // namespace silodem::render
