#include "silodem/studies/results/wall_run_result.h"

#include <cmath>
#include <limits>

#include "silodem/studies/json_units.h"

namespace silodem::studies {

using nlohmann::json;

json toJson(const SeriesResult& s) {
  return {{"time", quantities(s.time, "tau")},
          {"wall_distance", quantities(s.wallDistance, "d")},
          {"apparent_mass", quantities(s.apparentMass, "1")},
          {"saturation_stress", quantities(s.saturationStress, "mg/d^2")},
          {"height", quantities(s.height, "d")},
          {"kinetic_energy", quantities(s.kineticEnergy, "mgd")},
          {"phase", s.phase}};
}

SeriesResult seriesFromJson(const json& j) {
  SeriesResult s;
  s.time = readQuantities(j, "time");
  s.wallDistance = readQuantities(j, "wall_distance");
  s.apparentMass = readQuantities(j, "apparent_mass");
  s.saturationStress = readQuantities(j, "saturation_stress");
  s.height = readQuantities(j, "height");
  s.kineticEnergy = readQuantities(j, "kinetic_energy");
  s.phase = readMember<std::vector<std::string>>(j, "phase");
  const size_t n = s.time.size();
  for (size_t m : {s.wallDistance.size(), s.apparentMass.size(), s.saturationStress.size(), s.height.size(),
                   s.kineticEnergy.size(), s.phase.size()})
    if (m != n) throw ResultFormatError("the series arrays differ in length");
  return s;
}

json toJson(const DisplacementResult& d) {
  return {{"label", d.label},
          {"from", d.from},
          {"to", d.to},
          {"selection",
           {{"z_initial_min", quantity(d.zInitialMin, "d")},
            {"z_initial_max", quantity(d.zInitialMax, "d")},
            {"particles", d.particles}}},
          {"histogram", {{"bin_edges", quantities(d.histogramEdges, "d")}, {"counts", d.histogramCounts}}},
          {"map",
           {{"r_edges", quantities(d.rEdges, "d")},
            {"z_edges", quantities(d.zEdges, "d")},
            {"mean_dz", {{"values", numberRows(d.meanDz)}, {"unit", "d"}}},
            {"counts", d.mapCounts}}}};
}

DisplacementResult displacementFromJson(const json& j) {
  DisplacementResult d;
  d.label = readMember<std::string>(j, "label");
  d.from = readMember<std::string>(j, "from");
  d.to = readMember<std::string>(j, "to");
  readingPart("selection", [&] {
    const json& s = j.at("selection");
    d.zInitialMin = readQuantity(s, "z_initial_min");
    d.zInitialMax = readQuantity(s, "z_initial_max");
    d.particles = readMember<int64_t>(s, "particles");
  });
  readingPart("histogram", [&] {
    const json& h = j.at("histogram");
    d.histogramEdges = readQuantities(h, "bin_edges");
    d.histogramCounts = readMember<std::vector<int64_t>>(h, "counts");
  });
  readingPart("map", [&] {
    const json& m = j.at("map");
    d.rEdges = readQuantities(m, "r_edges");
    d.zEdges = readQuantities(m, "z_edges");
    d.meanDz = readNumberRows(m.at("mean_dz").at("values"));
    d.mapCounts = readMember<std::vector<std::vector<int64_t>>>(m, "counts");
  });
  return d;
}

json toJson(const WallRunResult& r) {
  json j;
  j["label"] = r.label;
  j["tag"] = r.tag;
  j["wall_velocity"] = quantity(r.wallVelocity, "d/tau");
  j["move_time"] = quantity(r.moveTime, "tau");
  j["move_distance"] = quantity(r.moveDistance, "d");
  j["relax_time"] = quantity(r.relaxTime, "tau");
  j["relaxed_to_threshold"] = r.relaxedToThreshold;
  j["snapshots"] = json::array();
  for (const SnapshotResult& s : r.snapshots) j["snapshots"].push_back(toJson(s));
  j["snapshot_distances_beyond_move"] = quantities(r.snapshotDistancesBeyondMove, "d");
  j["series"] = toJson(r.series);
  j["displacements"] = json::array();
  for (const DisplacementResult& d : r.displacements) j["displacements"].push_back(toJson(d));
  return j;
}

WallRunResult wallRunFromJson(const json& j) {
  WallRunResult r;
  r.label = readMember<std::string>(j, "label");
  r.tag = readMember<std::string>(j, "tag");
  r.wallVelocity = readQuantity(j, "wall_velocity");
  r.moveTime = readQuantity(j, "move_time");
  r.moveDistance = readQuantity(j, "move_distance");
  r.relaxTime = readQuantity(j, "relax_time");
  r.relaxedToThreshold = readMember<bool>(j, "relaxed_to_threshold");
  const json& snaps = j.at("snapshots");
  for (size_t k = 0; k < snaps.size(); ++k)
    r.snapshots.push_back(readingPart("snapshots[" + std::to_string(k) + "]", [&] { return snapshotFromJson(snaps[k]); }));
  r.snapshotDistancesBeyondMove = readQuantities(j, "snapshot_distances_beyond_move");
  r.series = readingPart("series", [&] { return seriesFromJson(j.at("series")); });
  const json& disp = j.at("displacements");
  for (size_t k = 0; k < disp.size(); ++k)
    r.displacements.push_back(
        readingPart("displacements[" + std::to_string(k) + "]", [&] { return displacementFromJson(disp[k]); }));
  return r;
}

RunSummary runSummary(const WallRunResult& run) {
  RunSummary sum;
  sum.label = run.label;
  sum.wallVelocity = run.wallVelocity;
  sum.moveDistance = run.moveDistance;
  if (run.snapshots.size() < 3) return sum;  // start, stop, relaxed: a finished run has them
  const SnapshotResult& start = run.snapshots.front();
  const SnapshotResult& stop = run.snapshots[run.snapshots.size() - 2];
  const SnapshotResult& relaxed = run.snapshots.back();
  double minSat = std::numeric_limits<double>::infinity(), minAt = 0;
  const SeriesResult& se = run.series;
  for (size_t k = 0; k < se.size(); ++k)
    if (se.phase[k] == "move" && std::isfinite(se.saturationStress[k]) && se.saturationStress[k] < minSat) {
      minSat = se.saturationStress[k];
      minAt = se.wallDistance[k];
    }
  sum.initialSaturationStress = start.saturationStress;
  sum.minSaturationStress = minSat;
  sum.minSaturationWallDistance = minAt;
  sum.stopSaturationStress = stop.saturationStress;
  sum.finalSaturationStress = relaxed.saturationStress;
  sum.initialApparentMass = start.apparentMass;
  sum.finalApparentMass = relaxed.apparentMass;
  sum.finalKappa = relaxed.janssen.ok ? relaxed.janssen.kappa : kNoValue;
  sum.finalL = relaxed.janssen.ok ? relaxed.janssen.l : kNoValue;
  sum.heightChangePercent = 100 * (relaxed.height - start.height) / start.height;
  return sum;
}

const std::vector<HeadlineField>& headlineFields() {
  static const std::vector<HeadlineField> fields{
      {"initial_saturation_stress", "mg/d^2", &RunSummary::initialSaturationStress,
       "saturation stress before the wall moves"},
      {"min_saturation_stress", "mg/d^2", &RunSummary::minSaturationStress, "least saturation stress while moving"},
      {"min_saturation_wall_distance", "d", &RunSummary::minSaturationWallDistance,
       "wall travel at the least saturation stress"},
      {"stop_saturation_stress", "mg/d^2", &RunSummary::stopSaturationStress,
       "saturation stress when the wall stops"},
      {"final_saturation_stress", "mg/d^2", &RunSummary::finalSaturationStress, "saturation stress after relaxing"},
      {"initial_apparent_mass", "1", &RunSummary::initialApparentMass, "apparent mass before the wall moves"},
      {"final_apparent_mass", "1", &RunSummary::finalApparentMass, "apparent mass after relaxing"},
      {"final_kappa", "1", &RunSummary::finalKappa, "Janssen kappa after relaxing"},
      {"final_l", "d", &RunSummary::finalL, "Janssen l after relaxing"},
      {"height_change_percent", "%", &RunSummary::heightChangePercent, "pile height change after relaxing"}};
  return fields;
}

json toJson(const RunSummary& s) {
  json j = {{"label", s.label},
            {"wall_velocity", quantity(s.wallVelocity, "d/tau")},
            {"move_distance", quantity(s.moveDistance, "d")}};
  for (const HeadlineField& f : headlineFields()) j[f.key] = quantity(s.*f.member, f.unit);
  return j;
}

RunSummary runSummaryFromJson(const json& j) {
  RunSummary s;
  s.label = readMember<std::string>(j, "label");
  s.wallVelocity = readQuantity(j, "wall_velocity");
  s.moveDistance = readQuantity(j, "move_distance");
  for (const HeadlineField& f : headlineFields()) s.*f.member = readQuantity(j, f.key);
  return s;
}

}  // namespace silodem::studies
