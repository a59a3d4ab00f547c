// Study configuration: JSON round trips for every preset, strict parsing, range checks
// (including the time-step limits of the contact model), presets, the
// preset -> file -> --set layering, the table of fields and the text generated from it, and the
// fields a study replaces. Every bad input must name its field and its value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "silodem/studies/config_fields.h"
#include "silodem/studies/config_io.h"
#include "silodem/studies/config_reference.h"

using namespace silodem;
using namespace silodem::studies;
using nlohmann::json;

namespace {

// Field by field, so that a member missing from toJson (and so from the round trip) shows up.
void expectSame(const StudyConfig& a, const StudyConfig& b) {
  EXPECT_EQ(a.study, b.study);
  EXPECT_EQ(a.preset, b.preset);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.replicas_at_once, b.replicas_at_once);
  EXPECT_EQ(a.checkpoint_interval, b.checkpoint_interval);
  EXPECT_EQ(a.progress_interval, b.progress_interval);
  const ContactParams &ka = a.model.contact, &kb = b.model.contact;
  EXPECT_EQ(ka.law, kb.law);
  EXPECT_EQ(ka.kn, kb.kn);
  EXPECT_EQ(ka.kt, kb.kt);
  EXPECT_EQ(ka.gamma_n, kb.gamma_n);
  EXPECT_EQ(ka.gamma_t, kb.gamma_t);
  EXPECT_EQ(ka.mu, kb.mu);
  EXPECT_EQ(ka.mu_wall, kb.mu_wall);
  EXPECT_EQ(ka.d_ref, kb.d_ref);
  EXPECT_EQ(a.model.dt, b.model.dt);
  EXPECT_EQ(a.model.skin, b.model.skin);
  EXPECT_EQ(a.model.max_overlap, b.model.max_overlap);
  const PackingConfig &pa = a.packing, &pb = b.packing;
  EXPECT_EQ(pa.n, pb.n);
  EXPECT_EQ(pa.radius, pb.radius);
  EXPECT_EQ(pa.base_height, pb.base_height);
  EXPECT_EQ(pa.seed, pb.seed);
  EXPECT_EQ(pa.pour_rate, pb.pour_rate);
  EXPECT_EQ(pa.insert_gap, pb.insert_gap);
  EXPECT_EQ(pa.insert_height, pb.insert_height);
  EXPECT_EQ(pa.release_speed, pb.release_speed);
  EXPECT_EQ(pa.settle_threshold, pb.settle_threshold);
  EXPECT_EQ(pa.settle_max_time, pb.settle_max_time);
  const MeasureConfig &ma = a.measure, &mb = b.measure;
  EXPECT_EQ(ma.slab_thickness, mb.slab_thickness);
  EXPECT_EQ(ma.series_interval, mb.series_interval);
  EXPECT_EQ(ma.zeta_bins, mb.zeta_bins);
  EXPECT_EQ(ma.dz_min_z, mb.dz_min_z);
  EXPECT_EQ(ma.dz_top_exclude, mb.dz_top_exclude);
  EXPECT_EQ(ma.dz_bin, mb.dz_bin);
  EXPECT_EQ(ma.map_dr, mb.map_dr);
  EXPECT_EQ(ma.map_dz, mb.map_dz);
  EXPECT_EQ(ma.fit_top_exclude, mb.fit_top_exclude);
  EXPECT_EQ(ma.fit_base_exclude, mb.fit_base_exclude);
  EXPECT_EQ(ma.cg_width, mb.cg_width);
  EXPECT_EQ(ma.cg_spacing, mb.cg_spacing);
  EXPECT_EQ(ma.cg_moving, mb.cg_moving);
  const SweepConfig &sa = a.sweep, &sb = b.sweep;
  EXPECT_EQ(sa.speeds, sb.speeds);
  EXPECT_EQ(sa.move_distance, sb.move_distance);
  EXPECT_EQ(sa.move_time, sb.move_time);
  EXPECT_EQ(sa.snapshot_distances, sb.snapshot_distances);
  EXPECT_EQ(sa.relax_threshold, sb.relax_threshold);
  EXPECT_EQ(sa.relax_max_time, sb.relax_max_time);
}

// Every field set to something other than its default (and still valid).
StudyConfig allChanged() {
  StudyConfig c;
  c.study = "downward-sweep";
  c.preset = "paper";
  c.threads = 7;
  c.replicas_at_once = 3;
  c.checkpoint_interval = 33.5;
  c.progress_interval = 0.7;
  ContactParams& k = c.model.contact;
  k.law = NormalLaw::Hertz;
  k.kn = 1.5e5;
  k.kt = 3e4;
  k.gamma_n = 40.25;
  k.gamma_t = 3.5;
  k.mu = 0.4;
  k.mu_wall = 0.3;
  k.d_ref = 0.9;
  c.model.dt = 8e-5;
  c.model.skin = 0.25;
  c.model.max_overlap = 0.05;
  PackingConfig& p = c.packing;
  p.n = 1234;
  p.radius = 6.5;
  p.base_height = 2.5;
  p.seed = 18446744073709551557ull;  // above 2^63: the unsigned path must hold
  p.replicas = 3;
  p.pour_rate = 33;
  p.insert_gap = 1.5;
  p.insert_height = 5;
  p.release_speed = 0.5;
  p.settle_threshold = 2e-8;
  p.settle_max_time = 250;
  MeasureConfig& m = c.measure;
  m.slab_thickness = 0.5;
  m.series_interval = 0.25;
  m.zeta_bins = 25;
  m.dz_min_z = 8;
  m.dz_top_exclude = 4;
  m.dz_bin = 0.125;
  m.map_dr = 0.75;
  m.map_dz = 1.5;
  m.fit_top_exclude = 1;
  m.fit_base_exclude = 2.5;
  m.cg_width = 0.75;
  m.cg_spacing = 0.25;
  m.cg_moving = true;
  SweepConfig& s = c.sweep;
  s.speeds = {-0.02, -1e-3};
  s.move_distance = 1.25;
  s.move_time = 12;
  s.snapshot_distances = {0.1, 0.2};
  s.relax_threshold = 3e-8;
  s.relax_max_time = 80;
  return c;
}

// Leaves of a JSON tree as dotted paths.
void leaves(const json& j, const std::string& prefix,
            std::vector<std::pair<std::string, json>>& out) {
  if (!j.is_object()) {
    out.emplace_back(prefix, j);
    return;
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    leaves(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  }
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "silodem_test_config_" + name;
  std::ofstream(path) << text;
  return path;
}

std::vector<std::pair<std::string, std::string>> allStudyPresets() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const StudyInfo& s : listStudies()) {
    for (const PresetInfo& p : s.presets) out.emplace_back(s.name, p.name);
  }
  return out;
}

}  // namespace

// ---- Round trips --------------------------------------------------------------------------------

TEST(ConfigJson, RoundTripIsIdentityForEveryPreset) {
  auto combos = allStudyPresets();
  ASSERT_EQ(combos.size(), 16u);
  for (const auto& [study, preset] : combos) {
    SCOPED_TRACE(study + "/" + preset);
    const StudyConfig c = presetConfig(study, preset);
    EXPECT_EQ(c.study, study);
    EXPECT_EQ(c.preset, preset);
    EXPECT_NO_THROW(validate(c));
    expectSame(fromJson(toJson(c)), c);
    // Through text as well: a result's config is read back from result.json.
    expectSame(fromJson(json::parse(toJson(c).dump())), c);
    EXPECT_EQ(toJson(fromJson(toJson(c))), toJson(c));
    // With nothing layered on top, resolving gives the preset itself.
    const ResolvedConfig r = resolveConfig(study, preset, "", {});
    expectSame(r.config, c);
    EXPECT_EQ(r.json, toJson(c));
  }
}

TEST(ConfigJson, EveryFieldIsWrittenAndRead) {
  const StudyConfig c = allChanged();
  ASSERT_NO_THROW(validate(c));
  // Every leaf differs from the default, so a key toJson writes but fromJson ignores would
  // come back as the default and fail the comparison below.
  std::vector<std::pair<std::string, json>> changed, defaults;
  leaves(toJson(c), "", changed);
  leaves(toJson(StudyConfig{}), "", defaults);
  ASSERT_EQ(changed.size(), defaults.size());
  for (size_t i = 0; i < changed.size(); ++i) {
    ASSERT_EQ(changed[i].first, defaults[i].first);
    EXPECT_NE(changed[i].second, defaults[i].second) << changed[i].first;
  }
  expectSame(fromJson(json::parse(toJson(c).dump())), c);
}

TEST(ConfigJson, SchemaHasTheStructFieldNames) {
  const json j = toJson(StudyConfig{});
  auto keys = [](const json& o) {
    std::vector<std::string> k;
    for (auto it = o.begin(); it != o.end(); ++it) k.push_back(it.key());
    std::sort(k.begin(), k.end());
    return k;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(keys(j), (V{"checkpoint_interval", "measure", "model", "packing", "preset",
                        "progress_interval", "replicas_at_once", "study", "sweep", "threads"}));
  EXPECT_EQ(keys(j["model"]), (V{"d_ref", "dt", "gamma_n", "gamma_t", "kn", "kt", "law",
                                 "max_overlap", "mu", "mu_wall", "skin"}));
  EXPECT_EQ(keys(j["packing"]),
            (V{"base_height", "insert_gap", "insert_height", "n", "pour_rate", "radius",
               "release_speed", "replicas", "seed", "settle_max_time", "settle_threshold"}));
  EXPECT_EQ(keys(j["measure"]),
            (V{"cg_moving", "cg_spacing", "cg_width", "dz_bin", "dz_min_z", "dz_top_exclude", "fit_base_exclude",
               "fit_top_exclude", "map_dr", "map_dz", "series_interval", "slab_thickness", "zeta_bins"}));
  EXPECT_EQ(keys(j["sweep"]), (V{"move_distance", "move_time", "relax_max_time",
                                 "relax_threshold", "snapshot_distances", "speeds"}));
  EXPECT_EQ(j["model"]["law"], "hooke");
  EXPECT_TRUE(j["sweep"]["speeds"].is_array());
}

TEST(ConfigJson, MissingKeysKeepTheDefaults) {
  expectSame(fromJson(json::object()), StudyConfig{});
  const StudyConfig c = fromJson(json{{"packing", {{"n", 77}}}, {"model", json::object()}});
  StudyConfig expected;
  expected.packing.n = 77;
  expectSame(c, expected);
}

TEST(ConfigJson, IntegralFloatsAreIntegers) {
  // 5e4 is how one writes the paper's N; it parses as a JSON float.
  EXPECT_EQ(fromJson(json::parse(R"({"packing": {"n": 5e4}})")).packing.n, 50000);
  EXPECT_EQ(fromJson(json::parse(R"({"threads": 4.0})")).threads, 4);
}

// ---- Presets ------------------------------------------------------------------------------------

TEST(ConfigPresets, ListNamesFourStudiesWithThreePresets) {
  const auto studies = listStudies();
  ASSERT_EQ(studies.size(), 4u);
  EXPECT_EQ(studies[0].name, "pour");
  EXPECT_EQ(studies[1].name, "upward-sweep");
  EXPECT_EQ(studies[2].name, "downward-sweep");
  EXPECT_EQ(studies[3].name, "tradeoff");
  for (const StudyInfo& s : studies) {
    EXPECT_FALSE(s.description.empty());
    EXPECT_EQ(s.defaultPreset, "quick");
    ASSERT_EQ(s.presets.size(), 4u);
    EXPECT_EQ(s.presets[0].name, "quick");
    EXPECT_EQ(s.presets[1].name, "paper");
    EXPECT_EQ(s.presets[2].name, "tiny");
    EXPECT_EQ(s.presets[3].name, "paper-geometry");
    for (const PresetInfo& p : s.presets) EXPECT_FALSE(p.description.empty());
  }
}

TEST(ConfigPresets, ValuesOfTheBrief) {
  const StudyConfig qu = presetConfig("upward-sweep", "quick");
  EXPECT_EQ(qu.packing.n, 3000);
  EXPECT_EQ(qu.packing.radius, 5);
  EXPECT_EQ(qu.sweep.speeds, (std::vector<double>{0.1, 0.05}));
  EXPECT_EQ(qu.sweep.move_distance, 2);
  EXPECT_EQ(qu.sweep.snapshot_distances, (std::vector<double>{0.3, 1.0, 1.6}));
  EXPECT_EQ(qu.sweep.relax_max_time, 30);
  const StudyConfig qd = presetConfig("downward-sweep", "quick");
  EXPECT_EQ(qd.sweep.speeds, (std::vector<double>{-0.05}));
  EXPECT_EQ(qd.sweep.move_distance, 0.5);
  EXPECT_EQ(qd.sweep.snapshot_distances, (std::vector<double>{0.25}));
  // Short travels get delta-z bins to match: 20 over the travel (up keeps the default).
  EXPECT_EQ(qd.measure.dz_bin, 0.025);
  EXPECT_EQ(qu.measure.dz_bin, MeasureConfig{}.dz_bin);

  const StudyConfig pu = presetConfig("upward-sweep", "paper");
  EXPECT_EQ(pu.packing.n, 50000);
  EXPECT_EQ(pu.packing.radius, 10);
  EXPECT_EQ(pu.packing.pour_rate, PackingConfig{}.pour_rate);  // the runner scales it
  EXPECT_EQ(pu.packing.settle_max_time, 1000);
  EXPECT_EQ(pu.sweep.speeds, (std::vector<double>{0.1, 0.01, 1e-3, 1e-4, 1e-5}));
  EXPECT_EQ(pu.sweep.move_time, 1000);
  EXPECT_EQ(pu.sweep.snapshot_distances, (std::vector<double>{0.3, 1, 1.6, 7}));
  EXPECT_EQ(pu.sweep.relax_max_time, 200);
  const StudyConfig pd = presetConfig("downward-sweep", "paper");
  EXPECT_EQ(pd.sweep.speeds, (std::vector<double>{-0.1, -1e-2, -1e-3, -1e-4, -1e-5}));
  EXPECT_EQ(pd.sweep.move_time, 1000);
  EXPECT_EQ(pd.sweep.snapshot_distances, (std::vector<double>{0.1, 1, 10}));

  // The paper's scene at its fast walls only (issue: a paper-geometry run this machine finishes).
  const StudyConfig gu = presetConfig("upward-sweep", "paper-geometry");
  EXPECT_EQ(gu.packing.n, 50000);
  EXPECT_EQ(gu.packing.radius, 10);
  EXPECT_EQ(gu.packing.replicas, 1);
  EXPECT_EQ(gu.packing.settle_threshold, PackingConfig{}.settle_threshold);  // the paper's 1e-8
  EXPECT_EQ(gu.sweep.speeds, (std::vector<double>{0.1, 0.01}));
  EXPECT_EQ(gu.sweep.move_distance, 2);
  // Downward over the paper's 0.1 d: over 2 d the overlaps pass model.max_overlap (README).
  const StudyConfig gd = presetConfig("downward-sweep", "paper-geometry");
  EXPECT_EQ(gd.sweep.speeds, (std::vector<double>{-0.1, -0.01}));
  EXPECT_EQ(gd.sweep.move_distance, 0.1);
  EXPECT_EQ(gd.measure.dz_bin, 0.005);
  EXPECT_EQ(gd.measure.series_interval, 0.1);
  EXPECT_EQ(gu.measure.series_interval, MeasureConfig{}.series_interval);
  EXPECT_EQ(gu.measure.dz_bin, MeasureConfig{}.dz_bin);

  const StudyConfig tu = presetConfig("upward-sweep", "tiny");
  EXPECT_EQ(tu.packing.n, 400);
  EXPECT_EQ(tu.packing.radius, 3);
  EXPECT_EQ(tu.packing.pour_rate, 40);
  EXPECT_EQ(tu.packing.settle_threshold, 1e-6);
  EXPECT_EQ(tu.packing.settle_max_time, 100);
  EXPECT_EQ(tu.sweep.speeds, (std::vector<double>{0.1}));
  EXPECT_EQ(tu.sweep.move_distance, 0.5);
  EXPECT_EQ(tu.sweep.snapshot_distances, (std::vector<double>{0.25}));
  EXPECT_EQ(tu.sweep.relax_threshold, 1e-6);
  EXPECT_EQ(tu.sweep.relax_max_time, 20);
  EXPECT_EQ(tu.measure.dz_min_z, 3);
  EXPECT_EQ(tu.measure.dz_top_exclude, 2);
  EXPECT_EQ(tu.measure.fit_base_exclude, 2);
  EXPECT_EQ(tu.measure.series_interval, 0.5);
  EXPECT_EQ(presetConfig("downward-sweep", "tiny").sweep.speeds, (std::vector<double>{-0.1}));

  // A pour moves no wall, and shares its packing settings with the sweeps of the preset.
  const StudyConfig pp = presetConfig("pour", "paper");
  EXPECT_TRUE(pp.sweep.speeds.empty());
  EXPECT_EQ(pp.packing.n, pu.packing.n);
  EXPECT_EQ(pp.packing.radius, pu.packing.radius);
}

// ---- Bad inputs ---------------------------------------------------------------------------------

struct BadCase {
  const char* name;
  std::string study, preset;
  std::vector<std::string> sets;
  std::string file;   // contents of a --config file, or "" for none
  std::string field;  // expected ConfigError::field
  std::string value;  // expected ConfigError::value ("" = the config file's path, quoted)
  std::string more;   // further text what() must hold, e.g. the limit
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class ConfigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigBad, ThrowsNamingFieldAndValue) {
  const BadCase& c = GetParam();
  std::string path;
  if (!c.file.empty()) path = writeTemp(std::string(c.name) + ".json", c.file);
  const std::string value = c.value.empty() ? json(path).dump() : c.value;
  try {
    resolveConfig(c.study, c.preset, path, c.sets);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field, c.field) << what;
    EXPECT_EQ(e.value, value) << what;
    EXPECT_NE(what.find(c.field), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
    EXPECT_NE(what.find(c.more), std::string::npos) << what;
    EXPECT_FALSE(e.allowed.empty());
  }
  if (!path.empty()) std::remove(path.c_str());
}

const std::string U = "upward-sweep", D = "downward-sweep", Q = "quick";

INSTANTIATE_TEST_SUITE_P(
    Inputs, ConfigBad,
    ::testing::Values(
        BadCase{"n_zero", U, Q, {"packing.n=0"}, "", "packing.n", "0", "an integer >= 1"},
        BadCase{"n_negative", U, Q, {"packing.n=-5"}, "", "packing.n", "-5",
                "config error: packing.n = -5: must be an integer >= 1"},
        BadCase{"n_too_large", U, Q, {"packing.n=20000000"}, "", "packing.n", "20000000",
                "<= 10000000"},
        BadCase{"n_fraction", U, Q, {"packing.n=2.5"}, "", "packing.n", "2.5", "an integer"},
        BadCase{"n_string", U, Q, {"packing.n=abc"}, "", "packing.n", "\"abc\"", "an integer"},
        BadCase{"radius_small", U, Q, {"packing.radius=1"}, "", "packing.radius", "1", ">= 3"},
        // 2/omega_0 with omega_0 = sqrt(k_n/(1/2)) = 632.5: 3.162e-3.
        BadCase{"dt_unstable", U, Q, {"model.dt=0.01"}, "", "model.dt", "0.01",
                "<= 0.00316"},
        // t_c = pi/sqrt(4e5 - 50^2/4) = 4.971e-3, so at most 4.97e-4 for 10 steps.
        BadCase{"dt_few_steps", U, Q, {"model.dt=2e-3"}, "", "model.dt", "0.002",
                "<= 0.000497"},
        BadCase{"mu_negative", U, Q, {"model.mu=-1"}, "", "model.mu", "-1", ">= 0"},
        // 2 sqrt(k_n / 1) = 894.4
        BadCase{"overdamped", U, Q, {"model.gamma_n=1000"}, "", "model.gamma_n", "1000",
                "< 894"},
        BadCase{"law_unknown", U, Q, {"model.law=linear"}, "", "model.law", "\"linear\"",
                "hertz"},
        BadCase{"unknown_key_set", U, Q, {"packing.nn=3"}, "", "packing.nn", "3",
                "base_height"},
        BadCase{"unknown_top_key_set", U, Q, {"foo=1"}, "", "foo", "1", "threads"},
        BadCase{"set_below_leaf", U, Q, {"packing.n.x=1"}, "", "packing.n.x", "1",
                "no keys"},
        BadCase{"unknown_key_file", U, Q, {}, R"({"measure": {"zeta_bin": 10}})",
                "measure.zeta_bin", "10", "zeta_bins"},
        BadCase{"unknown_study", "sideways", Q, {}, "", "study", "\"sideways\"",
                "upward-sweep"},
        BadCase{"unknown_preset", U, "huge", {}, "", "preset", "\"huge\"", "tiny"},
        BadCase{"set_without_equals", U, Q, {"packing.n"}, "", "--set", "\"packing.n\"",
                "missing '='"},
        BadCase{"set_empty_key", U, Q, {"=3"}, "", "--set", "\"=3\"", "empty key"},
        BadCase{"upward_speed_negative", U, Q, {"sweep.speeds=[0.1,-0.1]"}, "",
                "sweep.speeds[1]", "-0.1", "> 0"},
        BadCase{"downward_speed_positive", D, Q, {"sweep.speeds=[0.1]"}, "",
                "sweep.speeds[0]", "0.1", "< 0"},
        BadCase{"speed_zero", U, Q, {"sweep.speeds=[0]"}, "", "sweep.speeds[0]", "0",
                "nonzero"},
        BadCase{"speed_too_fast", U, Q, {"sweep.speeds=[11]"}, "", "sweep.speeds[0]", "11",
                "<= 10"},
        BadCase{"speeds_empty", U, Q, {"sweep.speeds=[]"}, "", "sweep.speeds", "[]",
                "non-empty"},
        BadCase{"speeds_not_array", U, Q, {"sweep.speeds=0.1"}, "", "sweep.speeds", "0.1",
                "an array of numbers"},
        BadCase{"speed_not_number", U, Q, {"sweep.speeds=[0.1,\"x\"]"}, "",
                "sweep.speeds[1]", "\"x\"", "a number"},
        BadCase{"threads_fraction", U, Q, {"threads=1.5"}, "", "threads", "1.5", "integer"},
        BadCase{"threads_zero", U, Q, {"threads=0"}, "", "threads", "0", ">= 1"},
        BadCase{"zeta_bins_one", U, Q, {"measure.zeta_bins=1"}, "", "measure.zeta_bins", "1",
                ">= 2"},
        BadCase{"max_overlap_large", U, Q, {"model.max_overlap=0.6"}, "", "model.max_overlap",
                "0.6", "<= 0.5"},
        BadCase{"move_distance_zero", U, Q, {"sweep.move_distance=0"}, "",
                "sweep.move_distance", "0", "move_time"},
        BadCase{"seed_negative", U, Q, {"packing.seed=-1"}, "", "packing.seed", "-1",
                ">= 0"},
        BadCase{"model_not_object", U, Q, {"model=3"}, "", "model", "3", "an object"},
        BadCase{"bad_json_file", U, Q, {}, R"({"packing": {"n": 5,}})", "--config", "",
                "parse error"},
        BadCase{"file_not_object", U, Q, {}, "[1, 2]", "--config", "", "array"},
        BadCase{"file_other_study", U, Q, {}, R"({"study": "pour"})", "study", "\"pour\"",
                "config file"},
        BadCase{"set_other_preset", U, Q, {"preset=paper"}, "", "preset", "\"paper\"",
                "--set"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(ConfigBadFile, MissingFileNamesTheFile) {
  const std::string path = ::testing::TempDir() + "silodem_test_config_no_such_file.json";
  try {
    resolveConfig("pour", "quick", path, {});
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "--config");
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ConfigValidate, FirstBadFieldOfACodeBuiltConfig) {
  StudyConfig c = presetConfig("upward-sweep", "quick");
  c.packing.radius = std::numeric_limits<double>::infinity();
  try {
    validate(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "packing.radius");
    EXPECT_EQ(e.value, "Infinity");
  }
}

TEST(ConfigValidate, LimitsPrintedAreAccepted) {
  // The printed max dt is rounded down, so copying it into the config must pass.
  StudyConfig c = presetConfig("upward-sweep", "quick");
  c.model.dt = 0.000497;
  EXPECT_NO_THROW(validate(c));
  c.model.dt = 0.000498;
  EXPECT_THROW(validate(c), ConfigError);
}

TEST(ConfigValidate, MoveTimeReplacesMoveDistance) {
  StudyConfig c = presetConfig("upward-sweep", "quick");
  c.sweep.move_distance = 0;
  EXPECT_THROW(validate(c), ConfigError);
  c.sweep.move_time = 10;  // the fastest wall (0.1 d/tau) moves 1 d: the snapshots at 1 and 1.6 d are never taken
  EXPECT_THROW(validate(c), ConfigError);
  c.sweep.move_time = 20;
  EXPECT_NO_THROW(validate(c));
}

TEST(ConfigValidate, HertzWithSmallReferenceLengthIsStiffer) {
  // With d_ref < max_overlap the Hertz factor sqrt(delta/d_ref) exceeds 1 and tightens dt.
  StudyConfig c = presetConfig("upward-sweep", "quick");
  c.model.contact.law = NormalLaw::Hertz;
  EXPECT_NO_THROW(validate(c));
  c.model.dt = 2e-4;  // t_c/10 = 4.97e-4 at factor 1
  EXPECT_NO_THROW(validate(c));
  c.model.contact.d_ref = 0.001;  // factor sqrt(0.1/0.001) = 10: t_c/10 = 1.58e-4
  EXPECT_THROW(validate(c), ConfigError);
}

// ---- Valid overrides and layering ---------------------------------------------------------------

TEST(ConfigOverrides, SetsTakeEffect) {
  const ResolvedConfig r = resolveConfig(
      "upward-sweep", "quick", "",
      {"packing.n=500", "sweep.speeds=[0.2]", "model.law=hertz", "packing.seed=42",
       "threads = 3", "preset=\"quick\""});
  EXPECT_EQ(r.config.packing.n, 500);
  EXPECT_EQ(r.config.sweep.speeds, (std::vector<double>{0.2}));
  EXPECT_EQ(r.config.model.contact.law, NormalLaw::Hertz);
  EXPECT_EQ(r.config.packing.seed, 42u);
  EXPECT_EQ(r.config.threads, 3);
  EXPECT_EQ(r.json["packing"]["n"], 500);
  EXPECT_EQ(r.json["model"]["law"], "hertz");
  EXPECT_EQ(r.json["sweep"]["speeds"], json::parse("[0.2]"));
  // Untouched fields keep the preset's values.
  EXPECT_EQ(r.config.packing.radius, 5);
  EXPECT_EQ(r.config.sweep.snapshot_distances, (std::vector<double>{0.3, 1.0, 1.6}));
}

TEST(ConfigOverrides, LaterSetsWinAndObjectsMerge) {
  const ResolvedConfig r =
      resolveConfig("pour", "tiny", "",
                    {"packing.n=500", "packing.n=600", R"(packing={"radius": 4})",
                     R"(model.law="hertz")"});
  EXPECT_EQ(r.config.packing.n, 600);
  EXPECT_EQ(r.config.packing.radius, 4);
  EXPECT_EQ(r.config.packing.pour_rate, 40);  // merged, not replaced
  EXPECT_EQ(r.config.model.contact.law, NormalLaw::Hertz);
}

TEST(ConfigOverrides, FileOverPresetAndSetOverFile) {
  const std::string path = writeTemp("layers.json", R"({
    "study": "upward-sweep",
    "packing": {"radius": 4, "n": 700},
    "sweep": {"speeds": [0.05, 0.02, 0.01]}
  })");
  const ResolvedConfig r = resolveConfig("upward-sweep", "tiny", path, {"packing.n=800"});
  EXPECT_EQ(r.config.packing.radius, 4);                     // file over preset
  EXPECT_EQ(r.config.packing.n, 800);                        // set over file
  EXPECT_EQ(r.config.packing.settle_max_time, 100);          // preset kept
  EXPECT_EQ(r.config.sweep.speeds, (std::vector<double>{0.05, 0.02, 0.01}));  // replaced
  EXPECT_EQ(r.config.sweep.snapshot_distances, (std::vector<double>{0.25}));
  std::remove(path.c_str());
}

TEST(ConfigOverrides, ResolvedJsonFedBackGivesTheSameConfig) {
  // A result records r.json; running again with it as --config must reproduce the run.
  const ResolvedConfig r =
      resolveConfig("downward-sweep", "paper", "", {"packing.n=1000", "model.gamma_n=30"});
  const std::string path = writeTemp("feedback.json", r.json.dump(2));
  const ResolvedConfig again = resolveConfig("downward-sweep", "paper", path, {});
  expectSame(again.config, r.config);
  EXPECT_EQ(again.json, r.json);
  std::remove(path.c_str());
}

TEST(ConfigOverrides, ValueParsing) {
  json j = json::object();
  applySet(j, "packing.radius=1e1");
  applySet(j, "study=pour");
  applySet(j, "preset=\"tiny\"");
  applySet(j, "sweep.snapshot_distances=[]");
  EXPECT_TRUE(j["packing"]["radius"].is_number());
  EXPECT_EQ(j["packing"]["radius"], 10.0);
  EXPECT_EQ(j["study"], "pour");
  EXPECT_EQ(j["preset"], "tiny");
  EXPECT_TRUE(j["sweep"]["snapshot_distances"].is_array());
}

TEST(ConfigOverrides, UnknownKeyListsTheLevel) {
  json j = toJson(StudyConfig{});
  try {
    applySet(j, "sweep.speed=[0.1]");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "sweep.speed");
    EXPECT_EQ(e.value, "[0.1]");
    EXPECT_NE(e.allowed.find("speeds"), std::string::npos);
    EXPECT_NE(e.allowed.find("relax_max_time"), std::string::npos);
    EXPECT_EQ(e.allowed.find("radius"), std::string::npos);  // another level's key
  }
  EXPECT_EQ(j, toJson(StudyConfig{}));  // a refused set changes nothing
}

TEST(ConfigMerge, DeepMergeReplacesArrays) {
  json base = json::parse(R"({"a": {"b": 1, "c": [1, 2, 3]}, "d": 4})");
  mergeInto(base, json::parse(R"({"a": {"c": [9], "e": {"f": 5}}, "d": {"g": 6}})"));
  EXPECT_EQ(base, json::parse(R"({"a": {"b": 1, "c": [9], "e": {"f": 5}}, "d": {"g": 6}})"));
}

TEST(ConfigMerge, MergeFileLeavesBaseAlone) {
  const std::string path = writeTemp("merge.json", R"({"threads": 5})");
  const json base = toJson(StudyConfig{});
  const json merged = mergeFile(base, path);
  EXPECT_EQ(merged["threads"], 5);
  EXPECT_EQ(base["threads"], 2);
  std::remove(path.c_str());
}

// ---- The table of fields ------------------------------------------------------------------------

TEST(ConfigTable, ItsKeysAreExactlyTheLeavesOfTheJson) {
  // The tradeoff's JSON is the only one that holds every section.
  std::vector<std::pair<std::string, json>> all;
  leaves(toJson(presetConfig("tradeoff", "quick")), "", all);
  std::vector<std::string> fromJsonKeys, fromTable;
  for (const auto& [key, value] : all) fromJsonKeys.push_back(key);
  for (const ConfigField& f : configFields()) fromTable.push_back(f.key);
  std::sort(fromJsonKeys.begin(), fromJsonKeys.end());
  std::sort(fromTable.begin(), fromTable.end());
  EXPECT_EQ(fromJsonKeys, fromTable);
}

TEST(ConfigTable, SectionsAreContiguousAfterTheTopLevel) {
  // The reader refuses a section's unknown keys when the next section begins (config_io.cpp).
  std::vector<std::string> seen;
  for (const ConfigField& f : configFields()) {
    if (!seen.empty() && seen.back() == sectionOf(f)) continue;
    EXPECT_EQ(std::find(seen.begin(), seen.end(), sectionOf(f)), seen.end()) << f.key << " after another section";
    seen.push_back(sectionOf(f));
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front(), "");
}

TEST(ConfigTable, EveryRowIsComplete) {
  for (const StudyInfo& s : listStudies()) EXPECT_NE(studyBit(s.name), 0u) << s.name;
  unsigned named = 0;
  for (const StudyInfo& s : listStudies()) named |= studyBit(s.name);
  EXPECT_EQ(named, static_cast<unsigned>(kStudyAll));
  for (const ConfigField& f : configFields()) {
    SCOPED_TRACE(f.key);
    EXPECT_EQ(findField(f.key), &f);
    EXPECT_FALSE(std::string(f.help).empty());
    EXPECT_NE(f.studies, 0u);
    EXPECT_FALSE(typeText(f).empty());
    // A replaced field is one the replacing study does not read, and what it uses instead is a
    // field of the table that it does read.
    EXPECT_EQ(f.replacedIn != 0, f.replacedBy != nullptr);
    if (!f.replacedIn) continue;
    EXPECT_EQ(f.studies & f.replacedIn, 0u);
    bool namesAField = false;
    for (const ConfigField& g : configFields())
      namesAField = namesAField || (std::string(f.replacedBy).find(g.key) != std::string::npos && (g.studies & f.replacedIn));
    EXPECT_TRUE(namesAField) << f.replacedBy;
  }
}

TEST(ConfigTable, EachFieldIsReadIntoTheMemberItIsWrittenFrom) {
  const StudyConfig base = presetConfig("tradeoff", "quick");
  for (const ConfigField& f : configFields()) {
    if (std::string(f.key) == "study") continue;  // another study has another JSON
    SCOPED_TRACE(f.key);
    StudyConfig changed = base;
    std::visit(
        [](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, NormalLaw>) *p = *p == NormalLaw::Hooke ? NormalLaw::Hertz : NormalLaw::Hooke;
          else if constexpr (std::is_same_v<T, bool>) *p = !*p;
          else if constexpr (std::is_same_v<T, std::string>) *p += "x";
          else if constexpr (std::is_same_v<T, std::vector<double>>) p->push_back(0.125);
          else if constexpr (std::is_same_v<T, std::vector<int>>) p->push_back(9);
          else *p += 3;
        },
        f.ref(changed));
    // Exactly this key changes in the JSON, and reads back to the same config.
    const json patch = json::diff(toJson(base), toJson(changed));
    ASSERT_EQ(patch.size(), 1u) << patch;
    const std::string path = std::string("/") + f.key;
    EXPECT_EQ(patch[0]["path"].get<std::string>().substr(0, path.size()), [&] {
      std::string p = path;
      std::replace(p.begin(), p.end(), '.', '/');
      return p;
    }());
    EXPECT_EQ(toJson(fromJson(toJson(changed))), toJson(changed));
  }
}

TEST(ConfigTable, RefusalsStateTheRangeOfTheTable) {
  StudyConfig c = presetConfig("upward-sweep", "quick");
  c.packing.n = 0;
  try {
    validate(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.allowed, "an integer " + rangeText(*findField("packing.n")));
  }
  c = presetConfig("upward-sweep", "quick");
  c.model.skin = 3;
  try {
    validate(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.allowed, rangeText(*findField("model.skin")));
    EXPECT_EQ(e.allowed, "> 0 and <= 2");
  }
}

// ---- Generated text -----------------------------------------------------------------------------

TEST(ConfigReference, TheCommittedDocsAreTheGeneratedText) {
  const std::string path = std::string(SILODEM_SOURCE_DIR) + "/docs/config.md";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path << " is missing: write it with `silodem config-reference > docs/config.md`";
  const std::string committed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(committed, configReferenceMarkdown())
      << path << " is stale: regenerate it with `silodem config-reference > docs/config.md`";
}

TEST(ConfigReference, NamesEveryFieldOnceWithItsRange) {
  const std::string md = configReferenceMarkdown();
  for (const ConfigField& f : configFields()) {
    const std::string row = "| `" + std::string(f.key) + "` |";
    const size_t at = md.find(row);
    ASSERT_NE(at, std::string::npos) << f.key;
    EXPECT_EQ(md.find(row, at + 1), std::string::npos) << f.key << " twice";
    const std::string line = md.substr(at, md.find('\n', at) - at);
    std::string help;  // as a table cell holds it
    for (const char ch : std::string(f.help)) help += ch == '|' ? std::string("\\|") : std::string(1, ch);
    EXPECT_NE(line.find(help), std::string::npos) << line;
    EXPECT_EQ(std::count(line.begin(), line.end(), '|') - std::count(line.begin(), line.end(), '\\'), 7) << line;
  }
}

TEST(ConfigReference, AnnotatedConfigHasALineAFieldOfTheStudy) {
  const std::string upward = annotatedConfig(presetConfig("upward-sweep", "quick"));
  EXPECT_NE(upward.find("packing.n = 3000  "), std::string::npos) << upward;
  EXPECT_NE(upward.find("model.dt = 0.0001 tau"), std::string::npos) << upward;
  EXPECT_EQ(upward.find("tradeoff."), std::string::npos) << upward;
  const std::string tradeoff = annotatedConfig(presetConfig("tradeoff", "quick"));
  EXPECT_NE(tradeoff.find("[not used by tradeoff: its scene size is tradeoff.n]"), std::string::npos) << tradeoff;
  EXPECT_NE(tradeoff.find("tradeoff.n = 800"), std::string::npos) << tradeoff;
  EXPECT_EQ(std::count(tradeoff.begin(), tradeoff.end(), '\n'), static_cast<long>(configFields().size()));
}

// ---- Fields a study replaces --------------------------------------------------------------------

TEST(ConfigReplaced, EverySetOfAFieldTheTradeoffReplacesIsRefused) {
  // Even at the preset's value: the tradeoff would run at tradeoff.n whatever packing.n says.
  const json preset = toJson(presetConfig("tradeoff", "tiny"));
  int refused = 0;
  for (const ConfigField& f : configFields()) {
    if (!(f.replacedIn & kStudyTradeoff)) continue;
    SCOPED_TRACE(f.key);
    const std::string value = preset[sectionOf(f)][nameOf(f)].dump();
    try {
      resolveConfig("tradeoff", "tiny", "", {std::string(f.key) + "=" + value});
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field, f.key);
      EXPECT_EQ(e.problem, "not used by study tradeoff: " + std::string(f.replacedBy));
      ++refused;
    }
    // The sweeps read it.
    const std::string upward = toJson(presetConfig("upward-sweep", "tiny"))[sectionOf(f)][nameOf(f)].dump();
    EXPECT_NO_THROW(resolveConfig("upward-sweep", "tiny", "", {std::string(f.key) + "=" + upward}));
  }
  // Runner::baseConfig (tradeoff.cpp) overrides these nine, and the tradeoff has replicas of
  // its own (tradeoff.replicas) in place of packing.replicas.
  EXPECT_EQ(refused, 10);
}

TEST(ConfigReplaced, TheMessageNamesTheFieldToSetInstead) {
  try {
    resolveConfig("tradeoff", "quick", "", {"packing.n=5000"});
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "packing.n");
    EXPECT_EQ(e.value, "5000");
    EXPECT_NE(std::string(e.what()).find("packing.n = 5000: not used by study tradeoff: its scene size is tradeoff.n"),
              std::string::npos)
        << e.what();
  }
  // A whole section set at once is looked into.
  try {
    resolveConfig("tradeoff", "quick", "", {R"(sweep={"speeds": [0.2]})"});
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "sweep.speeds");
    EXPECT_NE(std::string(e.what()).find("tradeoff.wall_speed"), std::string::npos) << e.what();
  }
}

TEST(ConfigReplaced, AFileMayRepeatThePresetsValueButNotChangeIt) {
  // A saved tradeoff result's config holds every field, the replaced ones at the preset's values.
  const ResolvedConfig r = resolveConfig("tradeoff", "tiny", "", {"tradeoff.move_distance=0.3", "model.gamma_n=30"});
  const std::string saved = writeTemp("tradeoff_feedback.json", r.json.dump(2));
  const ResolvedConfig again = resolveConfig("tradeoff", "tiny", saved, {});
  EXPECT_EQ(again.json, r.json);
  std::remove(saved.c_str());

  const std::string changed = writeTemp("tradeoff_packing.json", R"({"packing": {"settle_threshold": 1e-9}})");
  try {
    resolveConfig("tradeoff", "tiny", changed, {});
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "packing.settle_threshold");
    EXPECT_NE(std::string(e.what()).find("tradeoff.settle_threshold"), std::string::npos) << e.what();
    EXPECT_NE(e.allowed.find("the preset's 1e-06"), std::string::npos) << e.what();
  }
  std::remove(changed.c_str());
}

TEST(ConfigReplaced, PresetsAndTheTradeoffsOwnFieldsStillLoad) {
  for (const char* preset : {"quick", "paper", "tiny"}) EXPECT_NO_THROW(resolveConfig("tradeoff", preset, "", {})) << preset;
  const ResolvedConfig r = resolveConfig("tradeoff", "tiny", "", {"tradeoff.n=350", "tradeoff.radius=3.5"});
  EXPECT_EQ(r.config.tradeoff.n, 350);
  EXPECT_EQ(r.config.tradeoff.radius, 3.5);
}
