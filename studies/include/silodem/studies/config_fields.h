#pragma once
// Every config field described once: its dotted key, where it lives in StudyConfig, its unit,
// its range, the studies that read it and one line of help. The reader, the range checks and
// the writer (config_io.cpp), `silodem show --fields` and the reference docs/config.md
// (config_reference.h) all walk this one table, so a field cannot be read under one name and
// written under another, or documented with a range the checks do not apply.
//
// Checks that relate a field to others (dt against the stability of the contact model, the
// tradeoff's sizes against its radius, ...) stay as code in config_io.cpp; a field's `rule`
// says in words what that code checks, for the reference.
#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "silodem/studies/study_config.h"

namespace silodem::studies {

// Where a field's value lives. The alternative is the field's type, and so its JSON type.
using FieldRef = std::variant<int*, double*, uint64_t*, bool*, std::string*, NormalLaw*,
                              std::vector<double>*, std::vector<int>*>;

// The studies of listStudies() as bits, so a field can name the ones that read it.
enum StudyBits : unsigned {
  kStudyPour = 1,
  kStudyUpward = 2,
  kStudyDownward = 4,
  kStudyTradeoff = 8,
  kStudyAll = 15,
};

// The bit of a study name; 0 for a name that is not a study.
unsigned studyBit(const std::string& study);

// lo < v (loOpen) or lo <= v, and v <= hi: the range of a number or an integer, or of each
// element of a list. A number must be finite too, even where lo and hi are infinite. Every
// integer field has both bounds: a value beyond int is refused naming them.
struct FieldRange {
  double lo = -std::numeric_limits<double>::infinity();
  bool loOpen = false;
  double hi = std::numeric_limits<double>::infinity();
};

struct ConfigField {
  const char* key;                 // dotted JSON path: "packing.n" (section "packing", name "n")
  FieldRef (*ref)(StudyConfig&);   // the member it is read into and written from
  const char* unit;                // "d", "tau", "mg/d", ...; "1" dimensionless; "" a count or a name
  FieldRange range;                // ignored for strings, booleans, the law and the seed
  unsigned studies;                // bits of the studies whose runs read the field
  const char* help;                // one line
  const char* rule = nullptr;      // what config_io.cpp checks against other fields, in words
  // A study that takes this field's value from a field of its own instead (bits), and which:
  // "its scene size is tradeoff.n". Giving the field a value there is refused, naming it.
  unsigned replacedIn = 0;
  const char* replacedBy = nullptr;
};

// The table, in the order the reader visits and the reference lists the fields: the top-level
// fields first, then one section after another.
const std::vector<ConfigField>& configFields();

// The field with this dotted key, or nullptr.
const ConfigField* findField(const std::string& key);

// "packing" of "packing.n"; "" for a top-level field.
std::string sectionOf(const ConfigField& field);
// "n" of "packing.n".
std::string nameOf(const ConfigField& field);

// Whether a study's JSON holds the field: every field, but the tradeoff grid only in the
// tradeoff's (other studies' results do not carry an unused section, and their configs may
// not name one).
bool inJsonOf(const ConfigField& field, const std::string& study);

// The field's type and range in words: "integer", "list of numbers"; "> 0 and <= 2",
// ">= 1 and <= 256", "finite", or "" where the type alone constrains the value. The range
// checks word their refusals with rangeText() too, so the reference says what they enforce.
std::string typeText(const ConfigField& field);
std::string rangeText(const ConfigField& field);

// The current value as JSON, as toJson() writes it.
nlohmann::json valueOf(const ConfigField& field, const StudyConfig& config);

}  // namespace silodem::studies
