// Writes the seed corpora for the fuzz targets into <dir>/{config,state_file,checkpoint}/:
// every preset's config and typical overrides, a real packing state, real checkpoints.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "silodem/studies/checkpoint.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/scene_setup.h"
#include "silodem/studies/scenes.h"
#include "silodem/studies/state_file.h"

using namespace silodem;
using namespace silodem::studies;
namespace fs = std::filesystem;

namespace {

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* sub : {"config", "state_file", "checkpoint"}) fs::create_directories(dir / sub);

  int k = 0;
  for (const StudyInfo& s : listStudies())
    for (const PresetInfo& p : s.presets) put(dir / "config" / ("preset" + std::to_string(k++) + ".json"),
                                             toJson(presetConfig(s.name, p.name)).dump(1));
  put(dir / "config" / "partial.json", R"({"packing": {"n": 500, "seed": 7}, "model": {"law": "hertz", "dt": 5e-5}})");
  put(dir / "config" / "sets.txt",
      "packing.n=500\nmodel.law=hertz\nsweep.speeds=[0.1,0.01]\nmeasure.zeta_bins=10\ncheckpoint_interval=30\n"
      "sweep.snapshot_distances=[0.3, 1]\npacking.seed=18446744073709551615\n");

  // A small rough base with grains settled on it: contacts with springs on pairs and walls.
  const StudyConfig cfg = presetConfig("upward-sweep", "tiny");
  Simulation sim(sceneFor(cfg));
  std::mt19937_64 rng(3);
  BaseSpec b;
  b.radius = cfg.packing.radius;
  addRoughBase(sim, b, rng);
  addLatticeColumn(sim, cfg.packing.radius, 2.6, 40, 1.05, rng);
  sim.setWallProgram(WallProgram({{1.0, 0.1}}));
  sim.step(3000);
  const EngineState state = sim.saveState();
  put(dir / "state_file" / "packing.state",
      encodeState(state, {{"kind", "packing"}, {"config", {{"packing", toJson(cfg)["packing"]}}}}));
  put(dir / "state_file" / "empty.state", encodeState(EngineState{}, {{"kind", "packing"}}));

  const nlohmann::json cfgJson = toJson(cfg);
  nlohmann::json study = {{"config", cfgJson}, {"packing_cache", "/tmp/packings"}, {"app", {{"render", false}}},
                          {"replica", 0}, {"stage", "runs"}, {"next_run", 0}, {"particle_steps", 12345}, {"resumes", 0},
                          {"wall_seconds", 1.5}, {"result", {{"config", cfgJson}, {"runs", nlohmann::json::array()}}}};
  CheckpointData relax;
  relax.header = {{"kind", "checkpoint"}, {"format", 1}, {"study", study},
                  {"phase", {{"tag", "relax"}, {"run", "run0"}, {"speed", 0.1}, {"done", 5000},
                             {"series", {{"time", quantities(std::vector<double>{0.0, 0.5, 1.0}, "tau")},
                                         {"saturation_stress", quantities(std::vector<double>{0.1, std::nan(""), HUGE_VAL}, "mg/d^2")}}},
                             {"chunk_left", 200}}}};
  relax.state = state;
  relax.kept = {state};
  put(dir / "checkpoint" / "relax.state", encodeCheckpoint(relax));
  CheckpointData between;
  between.header = {{"kind", "checkpoint"}, {"format", 1}, {"study", study}, {"phase", {{"tag", "between"}}}};
  put(dir / "checkpoint" / "between.state", encodeCheckpoint(between));
  return 0;
}
