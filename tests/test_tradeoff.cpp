// The tradeoff study end to end on a minimal grid (two dt, two skins, two replicas of each, 300
// grains): the skin changes nothing at all (errors and their paired uncertainty exactly 0), a
// larger dt costs restitution and energy accuracy at the rate velocity Verlet predicts, the
// replicas differ (the chaos they are there to measure), and a tradeoff stopped within a run
// and resumed from its checkpoint ends with the same results as one never stopped. Then its
// analysis and recommendations apart, on hand-made runs whose answers are known, and the
// result's JSON form.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "silodem/studies/atomic_file.h"
#include "silodem/studies/checkpoint.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/json_units.h"
#include "silodem/studies/study.h"
#include "silodem/studies/tradeoff.h"
#include "silodem/studies/tradeoff_analysis.h"
#include "silodem/studies/tradeoff_recommendations.h"

using namespace silodem::studies;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("silodem-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

StudyConfig minimalGrid() {
  StudyConfig c = presetConfig("tradeoff", "tiny");
  TradeoffConfig& t = c.tradeoff;
  t.dts = {1e-4, 2e-4};
  t.kns = {};
  t.skins = {0.3, 0.6};
  t.settle_thresholds = {};
  t.sizes = {};
  t.speeds = {};
  t.replicas = 2;
  t.noise_replicas = 0;
  t.seed_replica = false;
  c.threads = 1;
  validate(c);
  return c;
}

const json& runTagged(const json& result, const std::string& tag) {
  for (const json& r : result.at("runs"))
    if (r.at("tag") == tag) return r;
  throw std::runtime_error("no run " + tag);
}

double num(const json& j) { return j.get<double>(); }

// One uninterrupted run of the minimal grid, shared by the tests that only read it.
class TradeoffGrid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(tempDir("tradeoff"));
    const StudyConfig c = minimalGrid();
    StudyOptions o;
    o.outDir = (*dir_ / "out").string();
    o.packingCache = (*dir_ / "packings").string();
    result_ = new json(runStudy(c, o));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  static fs::path* dir_;
  static json* result_;
};
fs::path* TradeoffGrid::dir_ = nullptr;
json* TradeoffGrid::result_ = nullptr;

}  // namespace

TEST_F(TradeoffGrid, WritesACompleteResultWithEveryRun) {
  const json& r = *result_;
  EXPECT_TRUE(r.at("complete"));
  EXPECT_EQ(r.at("study"), "tradeoff");
  EXPECT_EQ(json::parse(readFile((*dir_ / "out" / "result.json").string())), r);
  ASSERT_EQ(r.at("runs").size(), 5u);  // base, dt 1e-4 (= base), dt 2e-4, skin 0.3 (= base), skin 0.6
  for (const json& run : r["runs"]) {
    EXPECT_EQ(run.at("status"), "ok") << run.at("tag");
    EXPECT_EQ(run.at("replicas").size(), 2u) << run.at("tag");
  }
  EXPECT_EQ(runTagged(r, "dt_0.0001").at("same_run_as"), "base");
  // 2 tolerances x 8 quantities.
  EXPECT_EQ(r.at("recommendations").size(), 16u);
  ASSERT_TRUE(r.at("pareto").contains("kappa"));
}

TEST_F(TradeoffGrid, TheSkinChangesNothingAtAll) {
  const json& run = runTagged(*result_, "skin_0.6");
  ASSERT_EQ(run.at("errors_relative_to"), "skin_0.3");
  for (const char* q : {"saturation_stress", "min_saturation_stress", "janssen_l", "kappa", "height_change_percent",
                        "max_overlap"}) {
    ASSERT_FALSE(run["errors"][q].is_null()) << q;
    EXPECT_EQ(num(run["errors"][q]), 0.0) << q;
    // Paired replicas (same nudges) differ by exactly nothing: the comparison is exact.
    EXPECT_EQ(num(run["error_uncertainty"][q]), 0.0) << q;
  }
}

TEST_F(TradeoffGrid, TheReplicasDiffer) {
  // A 1e-9 d nudge must change the outcome: that spread is what the replicas measure.
  const json& reps = runTagged(*result_, "base").at("replicas");
  bool differ = false;
  for (const char* q : {"saturation_stress", "kappa", "height_change_percent", "max_overlap"})
    differ = differ || reps[0]["results"][q] != reps[1]["results"][q];
  EXPECT_TRUE(differ);
  EXPECT_GT(num(runTagged(*result_, "base")["results_sem"]["max_overlap"]), 0.0);
}

TEST_F(TradeoffGrid, ALargerTimestepCostsAccuracyAsVerletPredicts) {
  const json& fine = runTagged(*result_, "dt_0.0001");
  const json& coarse = runTagged(*result_, "dt_0.0002");
  // Velocity Verlet's energy error is second order: doubling dt multiplies the drift by ~4.
  const double ratio = num(coarse["results"]["energy_drift"]["value"]) / num(fine["results"]["energy_drift"]["value"]);
  EXPECT_GT(ratio, 2.5);
  EXPECT_LT(ratio, 7.0);
  // The worst impact phase loses more restitution at the larger step.
  EXPECT_GT(num(coarse["errors"]["restitution"]), num(fine["errors"]["restitution"]));
  EXPECT_GT(num(coarse["errors"]["restitution"]), 0.0);
  // Cost: half the steps over the same simulated time.
  EXPECT_LT(num(coarse["particle_steps"]), 0.75 * num(fine["particle_steps"]));
  // A restitution within 5 % holds over the whole grid at these dt.
  bool found = false;
  for (const json& line : (*result_)["recommendations"]) {
    const std::string s = line;
    if (s.rfind("for restitution (worst impact phase) within 5 %", 0) == 0) {
      found = true;
      EXPECT_NE(s.find("dt: any of the grid"), std::string::npos) << s;
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(TradeoffGrid, StoppedWithinARunAndResumedEndsTheSame) {
  const fs::path dir = tempDir("tradeoff-resume");
  const StudyConfig c = minimalGrid();
  StudyOptions o;
  o.outDir = (dir / "out").string();
  o.packingCache = (*dir_ / "packings").string();  // the packing is the same: shared
  const std::string resultPath = o.outDir + "/result.json";
  // Stop as soon as two settings are in the result: within the wall run of the third.
  o.control.stopRequested = [&] {
    if (!fs::exists(resultPath)) return false;
    return json::parse(readFile(resultPath)).at("runs").size() >= 2;
  };
  EXPECT_THROW(runStudy(c, o), StopRequested);
  const json partial = json::parse(readFile(resultPath));
  EXPECT_FALSE(partial.at("complete"));
  ASSERT_GE(partial.at("runs").size(), 2u);
  ASSERT_LT(partial.at("runs").size(), 5u);

  // The checkpoint, not the partial result, is what a resume reads: it holds every replica run
  // that finished (the base setting's two) and was written by the interrupted wall run.
  const std::string cpPath = checkpointPath(o.outDir);
  const CheckpointData cp = loadCheckpointFile(cpPath);
  EXPECT_EQ(cp.header.at("phase").at("tag"), "move");
  EXPECT_EQ(cp.header.at("study").at("finished_replicas").size(), 2u);
  EXPECT_EQ(checkpointConfig(cp, cpPath).json, toJson(c));

  o.control.stopRequested = {};
  o.packingCache.clear();  // the checkpoint names it
  const json resumed = resumeStudy(cp, o);
  EXPECT_TRUE(resumed.at("complete"));
  EXPECT_EQ(resumed.at("provenance").at("resumes"), 1);
  ASSERT_EQ(resumed.at("runs").size(), result_->at("runs").size());
  for (size_t k = 0; k < resumed["runs"].size(); ++k) {
    EXPECT_EQ(resumed["runs"][k]["tag"], (*result_)["runs"][k]["tag"]);
    EXPECT_EQ(resumed["runs"][k]["results"], (*result_)["runs"][k]["results"]) << resumed["runs"][k]["tag"];
    EXPECT_EQ(resumed["runs"][k]["errors"], (*result_)["runs"][k]["errors"]) << resumed["runs"][k]["tag"];
  }
  EXPECT_EQ(resumed.at("recommendations"), result_->at("recommendations"));
  EXPECT_EQ(json::parse(readFile(resultPath)), resumed);
  // Nothing left to resume: the checkpoint went with the complete result.
  EXPECT_FALSE(fs::exists(cpPath));
  EXPECT_THROW(loadCheckpointFile(cpPath), StateFileError);
  fs::remove_all(dir);
}

TEST_F(TradeoffGrid, ACheckpointWithoutTheTradeoffsProgressIsRefused) {
  const fs::path dir = tempDir("tradeoff-bad-checkpoint");
  const StudyConfig c = minimalGrid();
  CheckpointData cp;
  cp.header = {{"kind", "checkpoint"},
               {"format", 1},
               {"study", {{"config", toJson(c)}, {"packing_cache", (*dir_ / "packings").string()}}},
               {"phase", {{"tag", "between"}}}};
  StudyOptions o;
  o.outDir = (dir / "out").string();
  try {
    resumeStudy(cp, o);
    ADD_FAILURE() << "a checkpoint without finished runs was resumed";
  } catch (const StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.state: not a valid silodem checkpoint: the tradeoff's progress"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("finished_replicas"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST_F(TradeoffGrid, TheResultReadsBackAsItWasWritten) {
  const TradeoffResult typed = tradeoffResultFromJson(*result_);
  EXPECT_EQ(toJson(typed), *result_);
  EXPECT_EQ(typed.runs.size(), 5u);
  EXPECT_EQ(typed.base.replicas, 2);
  // Another schema is refused, naming the version found and the one read.
  json old = *result_;
  old["schema_version"] = 1;
  try {
    (void)tradeoffResultFromJson(old);
    ADD_FAILURE() << "schema_version 1 was read";
  } catch (const ResultFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("schema_version 1 is not the version 2 this build reads"), std::string::npos)
        << e.what();
  }
  // A piece missing is named, with where it is.
  json broken = *result_;
  broken["runs"][2]["replicas"][1].erase("results");
  try {
    (void)tradeoffResultFromJson(broken);
    ADD_FAILURE() << "a replica without results was read";
  } catch (const ResultFormatError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("runs[2].replicas[1]: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("'results'"), std::string::npos) << e.what();
  }
}

TEST(TradeoffConfig, BadGridValuesNameTheField) {
  auto refused = [](const std::string& set, const std::string& field) {
    try {
      resolveConfig("tradeoff", "tiny", "", {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field, field) << e.what();
    }
  };
  refused("tradeoff.dts=[1e-4, 0.01]", "tradeoff.dts[1]");  // past 2/omega_0 = 3.16e-3
  refused("tradeoff.replicas=0", "tradeoff.replicas");
  refused("tradeoff.sizes=[300, 100]", "tradeoff.sizes[1]");  // R = 2.08 d
  refused("tradeoff.tolerances=[0]", "tradeoff.tolerances[0]");
  refused("tradeoff.speeds=[-0.1]", "tradeoff.speeds[0]");
  refused("tradeoff.nn=3", "tradeoff.nn");
  // Only the tradeoff has a grid.
  try {
    resolveConfig("upward-sweep", "tiny", "", {"tradeoff.replicas=2"});
    ADD_FAILURE() << "a grid was accepted for upward-sweep";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "tradeoff") << e.what();
  }
  // And the sweep studies' JSON does not carry one.
  EXPECT_FALSE(toJson(presetConfig("upward-sweep", "quick")).contains("tradeoff"));
  EXPECT_TRUE(toJson(presetConfig("tradeoff", "quick")).contains("tradeoff"));
}

namespace {

// A dt sweep of hand-made runs: each with a kappa error and its one-sigma uncertainty.
TradeoffResult syntheticDtSweep(const std::vector<std::array<double, 3>>& dtErrorSigma) {
  TradeoffResult r;
  for (const auto& [dt, e, u] : dtErrorSigma) {
    TradeoffRun run;
    run.sweep = "dt";
    run.value = dt;
    run.unit = "tau";
    run.tag = "dt_" + std::to_string(dt);
    run.status = "ok";
    run.reference = e == 0;
    run.errors = {{"kappa", e}};
    run.errorUncertainty = {{"kappa", u}};
    r.runs.push_back(run);
  }
  r.base.replicas = 3;
  r.noiseFloor.nudgedRms = {{"kappa", 0.2}};
  return r;
}

std::string kappaLine(const TradeoffResult& result, double tol) {
  for (const std::string& l : tradeoffRecommendations(result, {tol}))
    if (l.rfind("for kappa", 0) == 0) return l;
  return "";
}

}  // namespace

TEST(TradeoffRecommendations, CountOnlySettingsSurelyWithinTheTolerance) {
  // 1 % +- 2 x 0.5 % is surely within 5 %; 4 % +- 2 x 1 % might not be: dt stops at 2e-4.
  const TradeoffResult r = syntheticDtSweep({{1e-4, 0, 0}, {2e-4, 0.01, 0.005}, {4e-4, 0.04, 0.01}, {8e-4, 0.3, 0.01}});
  const std::string l = kappaLine(r, 0.05);
  EXPECT_NE(l.find("dt at most 0.0002 tau"), std::string::npos) << l;
  EXPECT_NE(l.find("dt = 0.0004 tau is off by 4 % +- 2 %: undecided at this precision"), std::string::npos) << l;
  // ...and where the grid surely breaks it.
  EXPECT_NE(l.find("undecided at this precision; surely not 0.0008 tau: off by 30 % +- 2 %)"), std::string::npos) << l;
  // Surely beyond: not called undecided.
  const TradeoffResult r2 = syntheticDtSweep({{1e-4, 0, 0}, {2e-4, 0.2, 0.01}});
  const std::string l2 = kappaLine(r2, 0.05);
  EXPECT_NE(l2.find("dt: only the reference 0.0001 tau (dt = 0.0002 tau is off by 20 % +- 2 %)"), std::string::npos)
      << l2;
  // Every setting surely within.
  const std::string l3 = kappaLine(syntheticDtSweep({{1e-4, 0, 0}, {2e-4, 0.001, 0.001}}), 0.05);
  EXPECT_NE(l3.find("dt: any of the grid (0.0001 tau .. 0.0002 tau)"), std::string::npos) << l3;
  // One run scatters by 0.2 / sqrt 2 = 14.1 %: 8 sigma^2 / tol^2 = 64 runs decide 5 %.
  EXPECT_NE(l.find("one run scatters by 14.1 %, so deciding 5 % takes about 64 runs a setting (this grid: 3)"),
            std::string::npos)
      << l;
}

TEST(TradeoffRecommendations, SayWhyASettingHasNoValue) {
  TradeoffResult r = syntheticDtSweep({{1e-4, 0, 0}, {2e-4, 0.01, 0.001}, {4e-4, 0.02, 0.001}});
  r.runs[2].status = "numerical failure: overlap";
  r.runs[2].errors.clear();
  EXPECT_NE(kappaLine(r, 0.05).find("dt at most 0.0002 tau (dt = 0.0004 tau is numerical failure: overlap)"),
            std::string::npos)
      << kappaLine(r, 0.05);
  // A reference without a value decides nothing.
  r.runs[0].errors["kappa"] = kNoValue;
  EXPECT_NE(kappaLine(r, 0.05).find("dt: no value at the reference"), std::string::npos) << kappaLine(r, 0.05);
  // Energy drift is a value below the tolerance, not an error within it.
  const std::vector<std::string> lines = tradeoffRecommendations(r, {0.01});
  EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const std::string& l) {
    return l.rfind("for energy drift below 1 %: ", 0) == 0;
  }));
}

// ---- The analysis on hand-made runs ----------------------------------------------------------

namespace {

TradeoffReplica replica(int nudge, double kappa, double seconds = 2, int64_t steps = 1000) {
  TradeoffReplica r;
  r.nudge = nudge;
  r.status = "ok";
  r.wallSeconds = seconds;
  r.particleSteps = steps;
  r.results = {{"kappa", kappa}};
  return r;
}

// An ok run of `sweep` whose kappa replicas are given, summed up as the runner does.
TradeoffRun runOf(const std::string& sweep, double value, const std::vector<double>& kappas, bool reference = false,
                  double radius = 3) {
  TradeoffRun r;
  r.sweep = sweep;
  r.value = value;
  r.tag = sweep + "_" + std::to_string(value);
  r.reference = reference;
  r.setting = TradeoffSetting{};
  r.setting->scene.radius = radius;
  for (size_t k = 0; k < kappas.size(); ++k) r.replicas.push_back(replica(static_cast<int>(k), kappas[k]));
  summariseReplicas(r);
  return r;
}

}  // namespace

TEST(TradeoffAnalysis, ReplicasAddUpToTheirMeanAndItsStandardError) {
  TradeoffRun r = runOf("dt", 1e-4, {1, 2, 3});
  r.replicas[2].wallSeconds = 5;  // 2 + 2 + 5
  r.replicas[2].particleSteps = 1001;
  summariseReplicas(r);
  EXPECT_EQ(r.status, "ok");
  EXPECT_DOUBLE_EQ(r.results.at("kappa"), 2.0);
  EXPECT_DOUBLE_EQ(r.resultsSem.at("kappa"), 1 / std::sqrt(3.0));  // s = 1 over sqrt(3) runs
  EXPECT_DOUBLE_EQ(r.wallSeconds, 3.0);                              // one run: the mean
  EXPECT_EQ(r.particleSteps, 1000);                                  // 3001 / 3, rounded
  EXPECT_DOUBLE_EQ(r.particleStepsPerSecond, 3001 / 9.0);
  // One replica without a value voids the mean; one run has no standard error.
  r.replicas[1].results["kappa"] = kNoValue;
  summariseReplicas(r);
  EXPECT_TRUE(std::isnan(r.results.at("kappa")));
  EXPECT_TRUE(std::isnan(runOf("dt", 1e-4, {2}).resultsSem.at("kappa")));
  // A failed replica is the run's status.
  r.replicas[2].status = "numerical failure: x";
  summariseReplicas(r);
  EXPECT_EQ(r.status, "numerical failure: x");
}

TEST(TradeoffAnalysis, AnErrorAndItsUncertaintyFromKnownReplicas) {
  // Paired replicas (the same nudges): the differences 0.1 and 0.3 have mean 0.2 and standard
  // error 0.1, against the reference's mean 2.1.
  std::vector<TradeoffRun> runs{runOf("dt", 1e-4, {2.0, 2.2}, true), runOf("dt", 2e-4, {2.1, 2.5})};
  fillErrors(runs);
  EXPECT_NEAR(runs[1].error("kappa"), 0.2 / 2.1, 1e-15);
  EXPECT_NEAR(runs[1].uncertainty("kappa"), 0.1 / 2.1, 1e-15);
  EXPECT_EQ(runs[1].errorsRelativeTo, runs[0].tag);
  EXPECT_EQ(runs[0].error("kappa"), 0.0);  // the reference against itself: exact
  EXPECT_EQ(runs[0].uncertainty("kappa"), 0.0);

  // Unpaired (other nudges): from the two standard errors, 0.1 of the reference's mean and 0.2
  // of the run's, sqrt(0.1^2 + 0.2^2) / 2.1.
  for (TradeoffReplica& rep : runs[1].replicas) rep.nudge += 5;
  fillErrors(runs);
  EXPECT_NEAR(runs[1].uncertainty("kappa"), std::sqrt(0.05) / 2.1, 1e-15);

  // The size sweep compares quantities that scale with R divided by it: l = 3 d at R = 3 d
  // is no error against l = 4 d at R = 4 d.
  std::vector<TradeoffRun> sizes{runOf("size", 300, {1}, false, 3), runOf("size", 700, {1}, true, 4)};
  sizes[0].results["janssen_l"] = 3;
  sizes[1].results["janssen_l"] = 4;
  fillErrors(sizes);
  EXPECT_DOUBLE_EQ(sizes[0].error("janssen_l"), 0.0);

  // Without an ok reference there are no errors.
  runs[0].status = "failed: x";
  fillErrors(runs);
  EXPECT_TRUE(runs[1].errors.empty());
}

TEST(TradeoffAnalysis, ModelPropertiesAreComparedWithoutNoise) {
  std::vector<TradeoffRun> runs{runOf("dt", 1e-4, {2}, true), runOf("dt", 2e-4, {2})};
  for (TradeoffRun& r : runs) {
    r.results["energy_drift"] = 0.003;
    r.resultsSem["energy_drift"] = 0;
    r.results["restitution"] = 0.9;
    r.resultsSem["restitution"] = 0;
  }
  runs[0].restitutionMin = 0.89;
  runs[0].restitutionMax = 0.9;
  runs[1].restitutionMin = 0.81;  // the worst phase, 0.09 below the reference's mean
  runs[1].restitutionMax = 0.95;
  fillErrors(runs);
  EXPECT_DOUBLE_EQ(runs[1].error("energy_drift"), 0.003);  // the drift is its own error
  EXPECT_NEAR(runs[1].error("restitution"), 0.09 / 0.9, 1e-15);
  EXPECT_EQ(runs[1].uncertainty("restitution"), 0.0);
}

TEST(TradeoffAnalysis, TheNoiseFloorOfOneRun) {
  std::vector<TradeoffRun> runs{runOf("base", 0, {2}), runOf("replica", 1, {2.2}), runOf("replica", 2, {1.6}),
                                runOf("replica", -1, {3})};
  runs[0].isBase = true;
  runs[1].tag = "replica_nudged_1e-9_1";
  runs[2].tag = "replica_nudged_1e-9_2";
  runs[3].tag = "seed+1";
  fillErrors(runs);
  const TradeoffNoiseFloor floor = noiseFloor(runs);
  EXPECT_NEAR(floor.nudgedMax.at("kappa"), 0.2, 1e-15);                         // |1.6 - 2| / 2
  EXPECT_NEAR(floor.nudgedRms.at("kappa"), std::sqrt((0.01 + 0.04) / 2), 1e-15);  // the seed's 0.5 not in it
  EXPECT_DOUBLE_EQ(floor.replicaErrors.at("seed+1").at("kappa"), 0.5);
  EXPECT_EQ(floor.nudgedMax.count("restitution"), 0u);  // model properties have no noise

  // One run a setting: the errors' uncertainty is that noise, with the seed's for the size sweep.
  std::vector<TradeoffRun> grid{runOf("dt", 1e-4, {2}, true), runOf("dt", 2e-4, {2.5}),
                                runOf("size", 300, {2.5}), runOf("size", 700, {2}, true)};
  fillErrors(grid);
  noiseUncertainty(grid, floor);
  EXPECT_DOUBLE_EQ(grid[1].uncertainty("kappa"), floor.nudgedRms.at("kappa"));
  EXPECT_NEAR(grid[2].uncertainty("kappa"), std::sqrt(0.025 + 0.25), 1e-15);
  EXPECT_EQ(grid[0].uncertainty("kappa"), 0.0);  // an error of exactly 0 stays exact
}

TEST(TradeoffAnalysis, AParetoFrontOfKnownPoints) {
  // (cost, error): A (1, 0.5), B (2, 0.3), C (3, 0.4) beaten by B, D (4, 0.1); E costs nothing
  // but equals its reference, F repeats another run, G is a replica, H failed: none of them
  // stands on the front.
  std::vector<TradeoffRun> runs;
  auto point = [&](const std::string& tag, double cost, double error) {
    TradeoffRun r;
    r.sweep = "dt";
    r.tag = tag;
    r.status = "ok";
    r.wallSeconds = cost;
    r.errors = {{"kappa", error}};
    runs.push_back(r);
    return &runs.back();
  };
  point("C", 3, 0.4);
  point("A", 1, 0.5);
  point("D", 4, 0.1);
  point("B", 2, 0.3);
  point("E", 0.5, 0);
  point("F", 0.1, 0.01)->sameRunAs = "A";
  point("G", 0.1, 0.01)->sweep = "replica";
  point("H", 0.1, 0.01)->status = "failed: x";
  const auto fronts = paretoFronts(runs);
  std::vector<std::string> tags;
  for (const TradeoffParetoPoint& p : fronts.at("kappa")) tags.push_back(p.tag);
  EXPECT_EQ(tags, (std::vector<std::string>{"A", "B", "D"}));
  EXPECT_DOUBLE_EQ(fronts.at("kappa")[1].wallSeconds, 2.0);
  EXPECT_TRUE(fronts.at("saturation_stress").empty());
}
