#pragma once
// Reading, writing, checking and layering StudyConfig. The order of layers is fixed:
// preset -> JSON file (--config) -> --set overrides -> strict parse -> range checks. Every
// failure is a ConfigError naming the field, the value and what would be accepted, so the
// user can fix the setting without reading the code.
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/study_config.h"

namespace silodem::studies {

// what(): "config error: <field> = <value>: [<problem>; ]must be <allowed>", e.g.
//   config error: packing.n = -5: must be an integer >= 1
//   config error: packing.nn = 3: unknown key; must be one of base_height, insert_gap, ...
struct ConfigError : std::runtime_error {
  ConfigError(std::string field, std::string value, std::string allowed,
              std::string problem = "");
  std::string field;    // dotted path ("packing.n", "sweep.speeds[1]") or "--config" / "--set"
  std::string value;    // the offending value as JSON text ("-5", "\"abc\"")
  std::string allowed;  // what would be accepted ("an integer >= 1")
  std::string problem;  // why, where the range alone does not say it; may be empty
};

// ---- JSON <-> StudyConfig ------------------------------------------------------------------

// Every field of the table (config_fields.h) that the study's JSON holds, one nested object
// per section, keys named as the struct members: {"study", "preset", "threads", ...,
// "model": {"law": "hooke"|"hertz", "kn", ...}, "packing": {...}, "measure": {...},
// "sweep": {...}}, and "tradeoff": {...} for study "tradeoff" only. Its text names cached
// packings (study.h), so it must not change for an unchanged config.
nlohmann::json toJson(const StudyConfig& config);

// Strict: an unknown key anywhere, or a value of the wrong JSON type, throws ConfigError.
// Keys that are absent keep the struct's default. Integers accept integral numbers only
// (5e4 is fine, 2.5 is not). Ranges are not checked here: see validate().
StudyConfig fromJson(const nlohmann::json& j);

// The range of every field in the study's JSON (the table's), then the checks across fields
// (the time-step limits of the contact model, ...), then the resource bounds
// (config_bounds.h); throws ConfigError for the first violation found.
void validate(const StudyConfig& config);

// ---- Studies and presets -------------------------------------------------------------------

inline constexpr const char* kDefaultPreset = "quick";

struct PresetInfo {
  std::string name;
  std::string description;  // one line
};

struct StudyInfo {
  std::string name;
  std::string description;  // one line
  std::vector<PresetInfo> presets;
  std::string defaultPreset;
};

std::vector<StudyInfo> listStudies();

// The full config of a preset of a study (study and preset fields filled in). Throws
// ConfigError (field "study" or "preset") listing the known names.
StudyConfig presetConfig(const std::string& study, const std::string& preset);

// ---- Layering ------------------------------------------------------------------------------

// Deep merge: objects are merged key by key, anything else (arrays included) in the overlay
// replaces what base holds.
void mergeInto(nlohmann::json& base, const nlohmann::json& overlay);

// The JSON object in a file. ConfigError with field "--config" when the file cannot be read,
// is not valid JSON (the parser's message is the problem) or is not an object.
nlohmann::json loadConfigFile(const std::string& path);

// base merged with loadConfigFile(path).
nlohmann::json mergeFile(const nlohmann::json& base, const std::string& path);

// One "key.path=value" override, merged into cfg. The value is parsed as JSON where it parses
// (numbers, true/false, arrays such as [0.1,0.01], "quoted strings", objects), else taken as a
// plain string (model.law=hertz). The path is checked against the schema of toJson(); an
// unknown key throws ConfigError listing the keys allowed at that level; a missing '='
// throws ConfigError with field "--set".
void applySet(nlohmann::json& cfg, const std::string& assignment);

struct ResolvedConfig {
  StudyConfig config;
  nlohmann::json json;  // toJson(config): what a result records as its config
};

// presetConfig(study, preset) -> toJson -> merge configFile (skipped when empty) -> apply sets
// in order -> fromJson -> validate. The file and the sets may name "study"/"preset" only with
// the same values as the arguments. Nor may they give a value to a field the study replaces by
// one of its own (ConfigField::replacedBy: the tradeoff's packing.n is tradeoff.n), which
// would be checked and then ignored: a --set of one is refused, and so is a file that changes
// one from the preset's value (a saved result's config repeats it, and loads).
ResolvedConfig resolveConfig(const std::string& study, const std::string& preset,
                             const std::string& configFile,
                             const std::vector<std::string>& sets);

}  // namespace silodem::studies
