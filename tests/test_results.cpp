// The typed results: one JSON pair per type that gives back what went in, the best-fit choice,
// and the statistics over replicas, on hand-made values whose answers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "silodem/studies/json_units.h"
#include "silodem/studies/results/comparison.h"
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/results/paper_comparison.h"
#include "silodem/studies/results/replica_stats.h"
#include "silodem/studies/results/study_result.h"

using namespace silodem::studies;

namespace {

FitResult okFit(const std::string& model, double l, double rms, int points) {
  FitResult f;
  f.ok = true;
  f.model = model;
  f.l = l;
  f.lErr = 0.1;
  f.kappa = 5.0 / l;
  f.kappaErr = 0.01;
  f.a = model == "vanel-clement" ? 2.0 : kNoValue;
  f.aErr = model == "vanel-clement" ? 0.2 : kNoValue;
  f.rmsResidual = rms;
  f.points = points;
  f.depthMin = 0;
  f.depthMax = 12;
  f.z0 = 20;
  f.rho = 1.1;
  return f;
}

SnapshotResult snapshot(const std::string& label, double saturation) {
  SnapshotResult s;
  s.label = label;
  s.time = 1.5;
  s.wallDistance = 0.25;
  s.particlesFile = "snapshots/" + label + ".csv";
  s.baseTop = 2;
  s.height = 20;
  s.heightDefinition = "mean top layer";
  s.packingFraction = 0.58;
  s.density = 1.1;
  s.packingFractionMethod = "exact";
  s.bulkRegion = {3, 4, 15};
  s.stress = {{3.5, 4.5}, {10, NAN}, {5, 6}, {40, 41}, 1.0, "virial-slab"};
  s.saturationStress = saturation;
  s.saturationSpread = 0.3;
  s.saturationDepthMin = 8;
  s.saturationDepthMax = 14;
  s.apparentMass = 0.6;
  s.baseLoad = 1800;
  s.janssen = okFit("janssen", 8, 0.2, 14);
  s.vanelClement = okFit("vanel-clement", 7, 0.15, 14);
  s.janssenReversed.model = "janssen-reversed";
  s.janssenReversed.reason = "did not converge";
  s.bestFit = bestFitModel(s.janssen, s.vanelClement, s.janssenReversed);
  s.zeta.binEdges = {0, 0.5, 1};
  s.zeta.bulk = {10, 5};
  s.zeta.wall = {1, 2};
  s.zeta.wallTop = {0, 3};
  s.zeta.coulombBulk = 0.01;
  s.kineticEnergyPerParticle = 1e-9;
  s.maxOverlap = 0.004;
  return s;
}

}  // namespace

TEST(Results, StudyResultRoundTripsThroughItsJson) {
  StudyResult r;
  r.study = "upward-sweep";
  r.preset = "quick";
  r.config = {{"packing", {{"radius", 5}}}};
  r.provenance = {"0.1.0", "abc", "Release", "2026-01-01T00:00:00Z", 2, "2026-01-01T00:01:00Z", 60, 2e6, 120000000, 1};
  r.replicas = 2;
  r.packings = {PackingResult{0, 1, "/tmp/p.state", 3000, 200, PourInfo{200, 9000000, 62, 30, 1e-8, 12},
                              snapshot("packing", 14)},
                PackingResult{1, 2, "/tmp/q.state", 3000, 201, std::nullopt, snapshot("packing", 15)}};
  WallRunResult run;
  run.label = "v_s=+0.1";
  run.tag = "run0";
  run.wallVelocity = 0.1;
  run.moveTime = 20;
  run.moveDistance = 2;
  run.relaxTime = 5;
  run.relaxedToThreshold = true;
  run.snapshots = {snapshot("start", 14), snapshot("stop", 11), snapshot("relaxed", 12)};
  run.series = {{0, 1, 2}, {0, 0.1, 0.1}, {0.6, 0.55, NAN}, {14, 11.5, 12}, {20, 20.1, 20.1}, {1e-3, 1e-3, 1e-9},
                {"move", "move", "relax"}};
  DisplacementResult d;
  d.label = "movement";
  d.from = "start";
  d.to = "stop";
  d.histogramEdges = {-1, 0, 1};
  d.histogramCounts = {4, 5};
  d.rEdges = {0, 5};
  d.zEdges = {10, 12, 14};
  d.meanDz = {{0.1}, {NAN}};
  d.mapCounts = {{3}, {0}};
  run.displacements = {d, d};
  r.runs = {run, run};
  r.runs[1].snapshots.back().saturationStress = 13;
  r.runReplica = {0, 1};
  r.summaries = {runSummary(r.runs[0]), runSummary(r.runs[1])};
  summarize(r);
  ASSERT_EQ(r.speeds.size(), 1u);
  EXPECT_DOUBLE_EQ(r.speeds[0][&RunSummary::finalSaturationStress].mean, 12.5);
  EXPECT_DOUBLE_EQ(r.initial.saturationStress.mean, 14.5);
  EXPECT_EQ(r.initial.bestFit.size(), 2u);
  ASSERT_EQ(r.bands.size(), 1u);
  EXPECT_EQ(r.bands[0].wallDistance.size(), 2u);  // the two movement samples
  const nlohmann::json j = toJson(r);
  EXPECT_EQ(j["schema_version"], kResultSchemaVersion);
  const StudyResult back = studyResultFromJson(j);
  EXPECT_EQ(toJson(back), j);
  EXPECT_TRUE(std::isnan(back.runs[0].series.apparentMass[2]));
  EXPECT_TRUE(std::isnan(back.runs[0].displacements[0].meanDz[1][0]));
  EXPECT_EQ(back.packings[0].pour->particleSteps, 9000000);
  EXPECT_FALSE(back.packings[1].pour);
  EXPECT_EQ(back.runReplica, r.runReplica);
}

TEST(Results, RunSummaryTakesTheMovingMinimumAndTheRelaxedFit) {
  WallRunResult run;
  run.label = "v_s=+0.1";
  run.wallVelocity = 0.1;
  run.snapshots = {snapshot("start", 14), snapshot("stop", 11), snapshot("relaxed", 12)};
  run.snapshots[2].height = 20.5;
  // The relaxation's 9 is lower but not moving; NaN samples are skipped.
  run.series = {{0, 1, 2, 3}, {0, 0.1, 0.2, 0.2}, {1, 1, 1, 1}, {14, NAN, 10.5, 9}, {20, 20, 20, 20}, {0, 0, 0, 0},
                {"move", "move", "move", "relax"}};
  const RunSummary s = runSummary(run);
  EXPECT_EQ(s.minSaturationStress, 10.5);
  EXPECT_EQ(s.minSaturationWallDistance, 0.2);
  EXPECT_EQ(s.stopSaturationStress, 11);
  EXPECT_EQ(s.finalSaturationStress, 12);
  EXPECT_EQ(s.finalL, 8);
  EXPECT_DOUBLE_EQ(s.heightChangePercent, 2.5);
  run.snapshots[2].janssen.ok = false;
  EXPECT_TRUE(std::isnan(runSummary(run).finalKappa));
}

TEST(Results, BestFitComparesResidualsPerDegreeOfFreedom) {
  // Vanel-Clement's 0.15 over 14 points with 2 parameters: 0.15 sqrt(14/12) = 0.162; Janssen's
  // 0.16 with 1: 0.16 sqrt(14/13) = 0.166. Vanel-Clement is better, but only just.
  EXPECT_EQ(bestFitModel(okFit("janssen", 8, 0.16, 14), okFit("vanel-clement", 7, 0.15, 14), FitResult{}),
            "vanel-clement");
  // 0.155 sqrt(14/13) = 0.1609 < 0.162: the extra parameter does not pay for itself.
  EXPECT_EQ(bestFitModel(okFit("janssen", 8, 0.155, 14), okFit("vanel-clement", 7, 0.15, 14), FitResult{}),
            "janssen");
  EXPECT_EQ(bestFitModel(FitResult{}, FitResult{}, okFit("janssen-reversed", 6, 3, 10)), "janssen-reversed");
  EXPECT_EQ(bestFitModel(FitResult{}, FitResult{}, FitResult{}), "none");
}

TEST(Results, ReplicaStatIsTheMeanAndStandardErrorOfTheFiniteValues) {
  const ReplicaStat s = replicaStat({1, 2, 3, 6, NAN});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  // Sample variance (4 + 1 + 0 + 9) / 3 = 14/3; standard error sqrt(14/3 / 4).
  EXPECT_DOUBLE_EQ(s.sem, std::sqrt(14.0 / 12.0));
  EXPECT_EQ(s.values.size(), 5u);
  const ReplicaStat one = replicaStat({2.5});
  EXPECT_EQ(one.mean, 2.5);
  EXPECT_TRUE(std::isnan(one.sem));
  const ReplicaStat none = replicaStat({NAN, NAN});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  const ReplicaStat back = replicaStatFromJson(toJson(s, "1"));
  EXPECT_EQ(back.mean, s.mean);
  EXPECT_EQ(back.sem, s.sem);
  EXPECT_TRUE(std::isnan(back.values[4]));
}

TEST(Results, SpeedSummaryAndSeriesBandOverReplicas) {
  RunSummary a, b;
  a.label = b.label = "v_s=+0.1";
  a.wallVelocity = b.wallVelocity = 0.1;
  a.finalKappa = 0.40;
  b.finalKappa = 0.44;
  const SpeedSummary s = summarizeSpeed({a, b});
  EXPECT_EQ(s.replicas, 2);
  EXPECT_DOUBLE_EQ(s[&RunSummary::finalKappa].mean, 0.42);
  EXPECT_NEAR(s[&RunSummary::finalKappa].sem, 0.02, 1e-15);  // |a - b| / 2 for two values
  EXPECT_EQ(toJson(speedSummaryFromJson(toJson(s))), toJson(s));

  SeriesResult x{{0, 1, 2, 3}, {0, 0.1, 0.2, 0.2}, {0.5, 0.4, 0.3, 0.3}, {10, 9, 8, 8}, {}, {}, {"move", "move", "move", "relax"}};
  SeriesResult y = x;
  y.apparentMass = {0.7, 0.6, 0.5, 0.5};
  y.phase = {"move", "move", "relax", "relax"};  // a shorter movement: the band keeps two samples
  const SeriesBand band = seriesBand({&x, &y});
  ASSERT_EQ(band.wallDistance.size(), 2u);
  EXPECT_DOUBLE_EQ(band.apparentMassMean[1], 0.5);
  EXPECT_NEAR(band.apparentMassSem[1], 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(band.saturationSem[0], 0);
}

TEST(Results, AMalformedPieceIsNamed) {
  nlohmann::json j = toJson(snapshot("stop", 11));
  j["janssen"].erase("kappa");
  try {
    snapshotFromJson(j);
    FAIL();
  } catch (const ResultFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("janssen.\"kappa\" is missing"), std::string::npos) << e.what();
  }
  j = toJson(snapshot("stop", 11));
  j["saturation_stress"]["value"] = "high";
  EXPECT_THROW(snapshotFromJson(j), ResultFormatError);
}

TEST(Results, ComparisonJudgesEachDifferenceByItsCombinedStandardError) {
  auto result = [](const std::string& study, double kappa0, double kappa1, double muWall) {
    StudyResult r;
    r.study = study;
    r.replicas = 2;
    r.config = {{"model", {{"mu_wall", muWall}}}, {"packing", {{"n", 100}}}};
    RunSummary a, b;
    a.label = b.label = "v_s=+0.1";
    a.wallVelocity = b.wallVelocity = 0.1;
    a.finalKappa = kappa0;
    b.finalKappa = kappa1;
    r.speeds = {summarizeSpeed({a, b})};
    return r;
  };
  // Means 0.40 and 0.46, standard errors 0.01 and 0.02: difference 0.06, sigma sqrt(5e-4).
  const std::vector<StudyResult> rs{result("upward-sweep", 0.39, 0.41, 0.5), result("upward-sweep", 0.44, 0.48, 0.3)};
  const Comparison c = compareResults({"A", "B"}, rs);
  ASSERT_EQ(c.config.size(), 1u);
  EXPECT_EQ(c.config[0].key, "model.mu_wall");
  const ComparedNumber* kappa = nullptr;
  for (const ComparedNumber& n : c.numbers)
    if (n.group == "v_s=+0.1" && n.key == "final_kappa") kappa = &n;
  ASSERT_NE(kappa, nullptr);
  EXPECT_NEAR(kappa->difference[1], 0.06, 1e-12);
  EXPECT_NEAR(kappa->sigma[1], std::sqrt(5e-4), 1e-12);
  EXPECT_NEAR(kappa->z[1], 0.06 / std::sqrt(5e-4), 1e-9);  // 2.68: beyond two standard errors
  EXPECT_TRUE(kappa->beyondTwoSigma());
  // One replica has no standard error: the difference cannot be judged.
  std::vector<StudyResult> single = rs;
  single[1].speeds = {summarizeSpeed({RunSummary{}})};
  single[1].speeds[0].wallVelocity = 0.1;
  for (const ComparedNumber& n : compareResults({"A", "B"}, single).numbers)
    if (n.key == "final_kappa") EXPECT_TRUE(std::isnan(n.z[1]));
  // Another study kind is refused, naming both.
  try {
    compareResults({"A", "B"}, {rs[0], result("downward-sweep", 0.4, 0.4, 0.5)});
    FAIL();
  } catch (const ResultFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("B is a downward-sweep study"), std::string::npos) << e.what();
  }
  // A speed the other result lacks is listed, not compared.
  std::vector<StudyResult> other = rs;
  other[1].speeds[0].wallVelocity = 0.01;
  EXPECT_EQ(compareResults({"A", "B"}, other).unmatched, (std::vector<std::string>{"v_s=+0.1"}));
}

TEST(Results, StudentTNeedsMoreStandardErrorsFromFewReplicas) {
  EXPECT_NEAR(studentT95(1), 12.706, 1e-3);
  EXPECT_NEAR(studentT95(4), 2.776, 1e-3);
  EXPECT_NEAR(studentT95(1000), 1.96, 1e-3);
  EXPECT_TRUE(std::isnan(studentT95(0)));
}

TEST(Results, PaperVerdictsFollowTheReplicas) {
  auto speed = [](double v, std::vector<double> finalSat, std::vector<double> minAt) {
    std::vector<RunSummary> runs(finalSat.size());
    for (size_t k = 0; k < runs.size(); ++k) {
      runs[k].label = "v_s=+" + formatNumber(v);
      runs[k].wallVelocity = v;
      runs[k].moveDistance = 2;
      runs[k].finalSaturationStress = finalSat[k];
      runs[k].minSaturationWallDistance = minAt[k];
      runs[k].heightChangePercent = 3.6 + 0.1 * k;
    }
    return summarizeSpeed(runs);
  };
  StudyResult r;
  r.study = "upward-sweep";
  r.replicas = 3;
  r.config = {{"measure", {{"series_interval", 1.0}}}};
  // Faster wall, larger final stress in every replica (paired differences 1.0, 1.2, 0.8): 10
  // standard errors, beyond Student's 4.3 for three replicas.
  r.speeds = {speed(0.1, {12.0, 12.5, 11.8}, {0.3, 0.4, 0.3}), speed(0.01, {11.0, 11.3, 11.0}, {0.9, 1.0, 1.1})};
  const PaperComparison c = compareWithPaper(r, 3000, 5);
  auto row = [&](const std::string& start) {
    for (const PaperRow& p : c.rows)
      if (p.claim.rfind(start, 0) == 0) return p;
    ADD_FAILURE() << "no row " << start;
    return PaperRow{};
  };
  EXPECT_EQ(row("final saturation stress").verdict, "agrees") << row("final saturation stress").reason;
  EXPECT_EQ(row("wall distance of the saturation-stress minimum, v_s=+0.1").verdict, "agrees");
  EXPECT_EQ(row("wall distance of the saturation-stress minimum, v_s=+0.01").verdict, "differs");
  EXPECT_EQ(row("pile height after relaxation, v_s=+0.1").verdict, "agrees");
  EXPECT_EQ(row("minimum saturation stress, v_s=+0.1").verdict, "not comparable");  // R = 5 d, not 10 d
  // One packing (the paper-geometry preset): no interval, so only the paper's "about" (10 %).
  // The verdict of the row starting with `claim` for one packing at 0.1 d/tau over 2 d.
  auto onePacking = [&](const std::string& claim, double RunSummary::*member, double value) {
    RunSummary run;
    run.label = "v_s=+0.1";
    run.wallVelocity = 0.1;
    run.moveDistance = 2;
    run.*member = value;
    r.replicas = 1;
    r.speeds = {summarizeSpeed({run})};
    for (const PaperRow& p : compareWithPaper(r, 50000, 10).rows)
      if (p.claim.rfind(claim, 0) == 0) return p.verdict;
    return std::string();
  };
  const std::string height = "pile height after relaxation", minAt = "wall distance of the saturation-stress minimum";
  EXPECT_EQ(onePacking(height, &RunSummary::heightChangePercent, 3.4), "agrees");  // |3.4 - 3.7| <= 0.37
  EXPECT_EQ(onePacking(height, &RunSummary::heightChangePercent, 3.2), "differs");
  // One series sample (0.1 d/tau times 1 tau) from 0.3 d, as the paper-geometry run measured
  // it: the wall distance is a sum of steps, 2e-14 short of 0.2 d.
  EXPECT_EQ(onePacking(minAt, &RunSummary::minSaturationWallDistance, 0.19999999999997964), "agrees");
  EXPECT_EQ(onePacking(minAt, &RunSummary::minSaturationWallDistance, 0.15), "differs");
  // Two replicas whose differences disagree in sign cannot tell.
  r.replicas = 2;
  r.speeds = {speed(0.1, {12.0, 11.0}, {0.3, 0.3}), speed(0.01, {11.5, 11.5}, {0.3, 0.3})};
  EXPECT_EQ([&] {
    for (const PaperRow& p : compareWithPaper(r, 3000, 5).rows)
      if (p.claim.rfind("final saturation stress", 0) == 0) return p.verdict;
    return std::string();
  }(), "not comparable");
}

// Replicas that agree more closely than their fits' own errors are judged by those errors.
TEST(Results, PaperKappaVerdictFallsBackOnTheFitsErrors) {
  StudyResult r;
  r.study = "upward-sweep";
  r.replicas = 2;
  for (int rep = 0; rep < 2; ++rep)
    for (double v : {0.1, 0.05}) {
      WallRunResult run;
      run.label = "v_s=+" + formatNumber(v);
      run.wallVelocity = v;
      run.moveDistance = 2;
      run.snapshots = {snapshot("start", 14), snapshot("stop", 11), snapshot("relaxed", 12)};
      FitResult& j = run.snapshots.back().janssen;
      j.kappa = (v == 0.1 ? 0.433 : 0.480) + 1e-4 * rep;  // the replicas agree to 1e-4
      j.kappaErr = 0.008;
      r.runs.push_back(run);
      r.runReplica.push_back(rep);
      r.summaries.push_back(runSummary(run));
    }
  r.packings.resize(2);
  summarize(r);
  for (const PaperRow& p : r.paper.rows)
    if (p.claim.rfind("kappa after relaxation", 0) == 0) {
      // 0.047 against sqrt(2 * 0.008^2 / 2) = 0.008: 5.87 fit errors, beyond 1.96.
      EXPECT_EQ(p.verdict, "agrees") << p.reason;
      EXPECT_NE(p.reason.find("fits' own errors"), std::string::npos) << p.reason;
      EXPECT_NE(p.reason.find("5.87"), std::string::npos) << p.reason;
      return;
    }
  FAIL() << "no kappa row";
}

TEST(Results, AValueIsWrittenToTheDigitsOfItsError) {
  EXPECT_EQ(formatWithError(18.350424, 0.1014546), "18.35 +- 0.10");
  EXPECT_EQ(formatWithError(0.60183046, 4.14e-5), "0.601830 +- 0.000041");
  EXPECT_EQ(formatWithError(470.052, 37.818), "470 +- 38");
  EXPECT_EQ(formatWithError(30177.3, 7385.9, " \u00b1 "), "30200 \u00b1 7400");
  EXPECT_EQ(formatWithError(0.4329, NAN), "0.4329");
  EXPECT_EQ(formatDuration(42.4), "42 s");
  EXPECT_EQ(formatDuration(321), "5 min 21 s");
  EXPECT_EQ(formatDuration(7650), "2 h 07 min");
}

TEST(Results, RatesForPeopleHaveAShortExponent) {
  EXPECT_EQ(formatRate(1.3512e7), "1.35e7");
  EXPECT_EQ(formatRate(9717008000.0), "9.72e9");
  EXPECT_EQ(formatRate(9.9996e6), "1e7");  // the mantissa's rounding carries into the exponent
  EXPECT_EQ(formatRate(3000), "3000");
}
