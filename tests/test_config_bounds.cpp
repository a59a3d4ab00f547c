// The resource bounds (config_bounds.h): every preset is inside them, and where a bound refuses
// a value, the limit its message prints is itself accepted.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "silodem/studies/config_bounds.h"
#include "silodem/studies/config_io.h"

using namespace silodem::studies;

namespace {

TEST(ConfigBounds, EveryPresetIsWithinThem) {
  for (const StudyInfo& s : listStudies())
    for (const PresetInfo& p : s.presets) EXPECT_NO_THROW(validate(presetConfig(s.name, p.name))) << s.name << " " << p.name;
}

// Sets one field to `bad`, expects a refusal naming it with "<op> <limit>", then sets the
// limit and expects it accepted.
void limitAccepted(const std::string& field, const std::function<void(StudyConfig&, double)>& setField, double bad) {
  StudyConfig c = presetConfig("upward-sweep", "tiny");
  setField(c, bad);
  try {
    validate(c);
    ADD_FAILURE() << field << " = " << bad << " accepted";
    return;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, field) << e.what();
    // An upper limit follows "<= " (after any lower one, as in ">= 0 and <= 5.71e+07").
    size_t at = e.allowed.find("<= ");
    if (at == std::string::npos) at = e.allowed.find(">= ");
    ASSERT_NE(at, std::string::npos) << e.what();
    setField(c, std::stod(e.allowed.substr(at + 3)));
    EXPECT_NO_THROW(validate(c)) << "the printed limit of: " << e.what();
  }
}

TEST(ConfigBounds, ThePrintedLimitIsAccepted) {
  limitAccepted("measure.map_dz", [](StudyConfig& c, double v) { c.measure.map_dz = v; }, 1e-8);
  limitAccepted("measure.map_dr", [](StudyConfig& c, double v) { c.measure.map_dr = v; }, 1e-300);
  limitAccepted("measure.slab_thickness", [](StudyConfig& c, double v) { c.measure.slab_thickness = v; }, 1e-12);
  limitAccepted("measure.dz_bin", [](StudyConfig& c, double v) { c.measure.dz_bin = v; }, 1e-300);
  limitAccepted("sweep.move_distance", [](StudyConfig& c, double v) { c.sweep.move_distance = v; }, 1e15);
  limitAccepted("sweep.relax_max_time", [](StudyConfig& c, double v) { c.sweep.relax_max_time = v; }, 1e12);
  limitAccepted("packing.pour_rate", [](StudyConfig& c, double v) { c.packing.pour_rate = v; }, 1e-300);
  limitAccepted("packing.radius", [](StudyConfig& c, double v) { c.packing.radius = v; }, 1e6);
  limitAccepted("model.kt", [](StudyConfig& c, double v) { c.model.contact.kt = v; }, 1e9);
}

TEST(ConfigBounds, StepCountsThatDoNotFitAreRefused) {
  // Once llround(move_time / dt) overflowed and a run of one step reported "complete".
  StudyConfig c = presetConfig("upward-sweep", "tiny");
  c.sweep.move_time = 1e308;
  EXPECT_THROW(validate(c), ConfigError);
  c.sweep.move_time = kMaxPhaseSteps * c.model.dt;  // exactly at the bound
  c.sweep.snapshot_distances.clear();
  c.sweep.relax_max_time = 1;
  c.measure.series_interval = 1000;
  EXPECT_NO_THROW(validate(c));
}

}  // namespace
