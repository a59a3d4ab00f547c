// StudyConfig <-> JSON, range checks, and the preset -> file -> --set layering, all walking
// the one table of fields (config_fields.h). The parser is strict on purpose: a misspelt key
// silently keeping its default would run a different study from the one the user asked for,
// possibly for hours.
#include "silodem/studies/config_io.h"

#include "config_text.h"
#include "silodem/studies/config_bounds.h"
#include "silodem/studies/config_fields.h"
#include "silodem/studies/strict_json.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace silodem::studies {

using nlohmann::json;

namespace {

using detail::limitDown;
using detail::num;
using detail::valueText;

constexpr double kPi = 3.14159265358979323846;
// A config is a few kB; a file of many MB is not one (and would be read whole).
constexpr uintmax_t kMaxConfigBytes = 16u << 20;

// Long values (a whole object under a misspelt key) would drown the message.
std::string valueText(const json& v) {
  std::string s = jsonText(v);
  return s.size() <= 120 ? s : s.substr(0, 117) + "...";
}


std::string join(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string keysOf(const json& object) {
  std::vector<std::string> names;
  for (auto it = object.begin(); it != object.end(); ++it) names.push_back(it.key());
  return "one of " + join(names);
}

// The value at a dotted key of the table, or nullptr where the key or its section is absent
// (or the section is not an object: the reader refuses that).
const json* lookup(const json& j, const ConfigField& f) {
  const std::string section = sectionOf(f);
  const json* level = &j;
  if (!section.empty()) {
    const auto s = j.find(section);
    if (s == j.end() || !s->is_object()) return nullptr;
    level = &*s;
  }
  const auto v = level->find(nameOf(f));
  return v == level->end() ? nullptr : &*v;
}

// ---- Strict reading of one field ---------------------------------------------------------------

[[noreturn]] void refuse(const std::string& field, const json& v, const std::string& allowed) {
  throw ConfigError(field, valueText(v), allowed);
}

// Integral floats count as integers so that "n": 5e4 works; 2.5 does not.
bool asInt64(const json& v, int64_t& out) {
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX)) return false;
    out = static_cast<int64_t>(u);
    return true;
  }
  if (v.is_number_integer()) {
    out = v.get<int64_t>();
    return true;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!(std::fabs(d) < 9.2e18) || d != std::floor(d)) return false;
    out = static_cast<int64_t>(d);
    return true;
  }
  return false;
}

// One value into a member of the field's type; a JSON type that does not fit is refused.
// Ranges are not checked here (validate() does), except that an integer must fit an int: the
// field's range words the message for one that does not.
class FieldReader {
 public:
  FieldReader(const std::string& field, const json& v, const FieldRange& range)
      : field_(field), v_(v), range_(range) {}

  void operator()(double* out) const {
    if (!v_.is_number()) refuse(field_, v_, "a number");
    *out = v_.get<double>();
  }
  void operator()(int* out) const {
    int64_t i = 0;
    if (!asInt64(v_, i)) refuse(field_, v_, "an integer");
    if (i < INT_MIN || i > INT_MAX) refuse(field_, v_, "an integer between " + num(range_.lo) + " and " + num(range_.hi));
    *out = static_cast<int>(i);
  }
  void operator()(uint64_t* out) const {
    const char* allowed = "an integer >= 0 and < 2^64";
    if (v_.is_number_unsigned()) {
      *out = v_.get<uint64_t>();
    } else if (v_.is_number_float()) {
      const double d = v_.get<double>();
      // Doubles are exact integers only up to 2^53; beyond that a seed would silently change.
      if (!(d >= 0 && d <= 9007199254740992.0 && d == std::floor(d))) refuse(field_, v_, allowed);
      *out = static_cast<uint64_t>(d);
    } else {
      refuse(field_, v_, allowed);  // a signed integer in nlohmann::json is negative here
    }
  }
  void operator()(bool* out) const {
    if (!v_.is_boolean()) refuse(field_, v_, "true or false");
    *out = v_.get<bool>();
  }
  void operator()(std::string* out) const {
    if (!v_.is_string()) refuse(field_, v_, "a string");
    *out = v_.get<std::string>();
  }
  void operator()(NormalLaw* out) const {
    if (v_ == "hooke") *out = NormalLaw::Hooke;
    else if (v_ == "hertz") *out = NormalLaw::Hertz;
    else refuse(field_, v_, "one of \"hooke\", \"hertz\"");
  }
  void operator()(std::vector<double>* out) const {
    list(out, "numbers", [](const json& e, double& x) {
      if (!e.is_number()) return false;
      x = e.get<double>();
      return true;
    });
  }
  void operator()(std::vector<int>* out) const {
    list(out, "integers", [](const json& e, int& x) {
      int64_t i = 0;
      if (!asInt64(e, i) || i < INT_MIN || i > INT_MAX) return false;
      x = static_cast<int>(i);
      return true;
    });
  }

 private:
  // An array whose every element `convert` accepts; the first it refuses is named with its index.
  template <class T, class Convert>
  void list(std::vector<T>* out, const std::string& elements, Convert convert) const {
    if (!v_.is_array()) refuse(field_, v_, "an array of " + elements);
    const std::string element = elements == "integers" ? "an integer" : "a number";
    std::vector<T> values(v_.size());
    for (size_t i = 0; i < v_.size(); ++i)
      if (!convert(v_[i], values[i])) refuse(field_ + "[" + std::to_string(i) + "]", v_[i], element);
    *out = std::move(values);
  }

  std::string field_;
  const json& v_;
  FieldRange range_;
};

// Every key of `object` must be one of `known`; `path` is the object's own dotted key.
void refuseUnknownKeys(const json& object, const std::string& path, const std::vector<std::string>& known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
      throw ConfigError(path.empty() ? it.key() : path + "." + it.key(), valueText(it.value()),
                        "one of " + join(known), "unknown key");
    }
  }
}

// ---- Range checks of one field ---------------------------------------------------------------

[[noreturn]] void fail(const std::string& field, double v, const std::string& allowed,
                       const std::string& problem = "") {
  throw ConfigError(field, valueText(v), allowed, problem);
}

void finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, v, "a finite number");
}

bool inRange(double v, const FieldRange& r) { return (r.loOpen ? v > r.lo : v >= r.lo) && v <= r.hi; }

// The field's range, on its value or on each element of a list. A refusal states the whole
// range: "must be > 0 and <= 2", "must be an integer >= 1 and <= 256".
class RangeCheck {
 public:
  explicit RangeCheck(const ConfigField& f) : field_(f.key), range_(f.range), text_(rangeText(f)) {}

  void operator()(const double* v) const { number(field_, *v); }
  void operator()(const int* v) const { integer(field_, *v); }
  void operator()(const std::vector<double>* v) const { each(*v, [&](const std::string& f, double x) { number(f, x); }); }
  void operator()(const std::vector<int>* v) const { each(*v, [&](const std::string& f, int x) { integer(f, x); }); }
  // The type alone constrains strings, booleans, the law and the seed.
  template <class T>
  void operator()(const T*) const {}

 private:
  void number(const std::string& field, double v) const {
    finite(field, v);
    if (!inRange(v, range_)) fail(field, v, text_);
  }
  void integer(const std::string& field, int v) const {
    if (!inRange(v, range_)) throw ConfigError(field, std::to_string(v), "an integer " + text_);
  }
  template <class T, class Check>
  void each(const std::vector<T>& v, Check check) const {
    for (size_t i = 0; i < v.size(); ++i) check(field_ + "[" + std::to_string(i) + "]", v[i]);
  }

  std::string field_;
  FieldRange range_;
  std::string text_;
};

// ---- Checks across fields (the `rule` of a field in the table, in code) ----------------------

void validateStudyAndPreset(const StudyConfig& c) {
  const std::vector<StudyInfo> studies = listStudies();
  std::vector<std::string> names;
  const StudyInfo* study = nullptr;
  for (const StudyInfo& s : studies) {
    names.push_back(s.name);
    if (s.name == c.study) study = &s;
  }
  if (!study) throw ConfigError("study", jsonText(c.study), "one of " + join(names));
  names.clear();
  bool presetKnown = false;
  for (const PresetInfo& p : study->presets) {
    names.push_back(p.name);
    presetKnown = presetKnown || p.name == c.preset;
  }
  if (!presetKnown) {
    throw ConfigError("preset", jsonText(c.preset), "one of " + join(names), "unknown preset of " + c.study);
  }
}

// Time-step limits of the Silbert law (docs/physics.md). Two masses meet in one scene: equal grains
// (m_eff = m/2) and a grain on the wall or the immobile base (m_eff = m = 1); each limit is
// taken at whichever is stricter. For Hertz the force factor sqrt(delta/d_ref) scales both the
// stiffness and the damping; it is at most max(1, sqrt(max_overlap/d_ref)) before a run stops.
void validateModelRules(const ModelConfig& m) {
  const ContactParams& c = m.contact;
  // Overdamping needs the least damping where omega_0 is smallest: m_eff = 1.
  const double omega0Wall = std::sqrt(c.kn);
  if (!(c.gamma_n < 2 * omega0Wall)) {
    fail("model.gamma_n", c.gamma_n, ">= 0 and < " + limitDown(2 * omega0Wall),
         "gamma_n >= 2 omega_0 = 2 sqrt(k_n/m) is overdamped: a grain would not bounce off "
         "the wall");
  }
  const double fMax =
      c.law == NormalLaw::Hertz ? std::max(1.0, std::sqrt(m.max_overlap / c.d_ref)) : 1.0;
  // Velocity Verlet diverges above dt = 2/omega_0; omega_0 is largest for m_eff = 1/2.
  const double omega0Max = std::sqrt(fMax * c.kn / 0.5);
  const double dtStable = 2 / omega0Max;
  if (!(m.dt <= dtStable)) {
    fail("model.dt", m.dt, "> 0 and <= " + limitDown(dtStable),
         "velocity Verlet is unstable above dt = 2/omega_0 = " + limitDown(dtStable) +
             " tau (omega_0 = sqrt(k_n/m_eff), m_eff = 1/2)");
  }
  // The tangential spring oscillates too: a solid sphere's contact point moves against k_t
  // with mass 2/7 m_eff (translation and rotation together), so omega_t = sqrt(3.5 k_t/m_eff).
  // The paper's k_t = 2/7 k_n gives omega_t = omega_0. A stiffer k_t once ran to exit 0 with a
  // wrong kappa. With Hertz k_t carries the same sqrt(delta/d_ref) factor as k_n.
  const double omegaT = std::sqrt(fMax * 3.5 * c.kt / 0.5);
  if (omegaT > 0 && !(m.dt <= 2 / omegaT)) {
    fail("model.kt", c.kt, ">= 0 and <= " + limitDown(4 / (m.dt * m.dt) * 0.5 / (3.5 * fMax)) + " at model.dt = " + num(m.dt),
         "the tangential spring is unstable above dt = 2/omega_t = " + limitDown(2 / omegaT) +
             " tau (omega_t = sqrt(3.5 k_t/m_eff), m_eff = 1/2); lower model.kt or model.dt");
  }
  // A contact must last at least 10 steps to resolve the bounce; t_c is shortest where
  // omega = sqrt(omega_0^2 - gamma^2/4) is largest. Overdamped cases never bounce: skipped.
  double tc = std::numeric_limits<double>::infinity();
  for (double mEff : {0.5, 1.0}) {
    for (double f : {1.0, fMax}) {
      const double omega2 = f * c.kn / mEff - f * f * c.gamma_n * c.gamma_n / 4;
      if (omega2 > 0) tc = std::min(tc, kPi / std::sqrt(omega2));
    }
  }
  if (!(m.dt <= tc / 10)) {
    fail("model.dt", m.dt, "> 0 and <= " + limitDown(tc / 10),
         "fewer than 10 steps per contact: t_c = pi/omega = " + limitDown(tc) + " tau");
  }
}

void validateMeasureRules(const MeasureConfig& m, double dt) {
  // Shorter than a step would still sample once a step: what was asked for cannot be had.
  if (!(m.series_interval >= dt))
    fail("measure.series_interval", m.series_interval, ">= model.dt = " + num(dt), "shorter than one time step");
}

void validateSweepRules(const SweepConfig& s, const std::string& study) {
  const bool up = study == "upward-sweep", down = study == "downward-sweep";
  if ((up || down) && s.speeds.empty()) {
    throw ConfigError("sweep.speeds", "[]", "a non-empty array of speeds for " + study);
  }
  for (size_t i = 0; i < s.speeds.size(); ++i) {
    const std::string field = "sweep.speeds[" + std::to_string(i) + "]";
    const double v = s.speeds[i];
    if (v == 0 || std::fabs(v) > 10) fail(field, v, "nonzero and with |v| <= 10 d/tau");
    if (up && !(v > 0)) fail(field, v, "> 0 and <= 10 (upward-sweep moves the wall up)");
    if (down && !(v < 0)) fail(field, v, "< 0 and >= -10 (downward-sweep moves the wall down)");
  }
  // move_time > 0 takes over from move_distance (study_config.h).
  if (!(s.move_time > 0) && !(s.move_distance > 0)) {
    fail("sweep.move_distance", s.move_distance, "> 0 (or set sweep.move_time > 0)");
  }
}

// The grid may go past the 10-steps-per-contact rule (that is what it measures) but not past
// the stability limit, where a run only explodes.
void validateTradeoffRules(const TradeoffConfig& t, const ModelConfig& m) {
  const double fMax =
      m.contact.law == NormalLaw::Hertz ? std::max(1.0, std::sqrt(m.max_overlap / m.contact.d_ref)) : 1.0;
  const double stableDt = 2 / std::sqrt(fMax * m.contact.kn / 0.5);
  for (size_t i = 0; i < t.dts.size(); ++i) {
    if (!(t.dts[i] < stableDt))
      fail("tradeoff.dts[" + std::to_string(i) + "]", t.dts[i], "> 0 and < " + limitDown(stableDt),
           "velocity Verlet is unstable above dt = 2/omega_0 at model.kn");
  }
  // Each k_n runs at dt scaled by sqrt(k_n0/k_n): its stability margin is the base one.
  for (size_t i = 0; i < t.sizes.size(); ++i) {
    // R scales as N^(1/3) at a fixed aspect: it must stay a bulk (packing.radius >= 3 d).
    const int v = t.sizes[i];
    const double r = t.radius * std::cbrt(static_cast<double>(v) / t.n);
    if (r < 3)
      throw ConfigError("tradeoff.sizes[" + std::to_string(i) + "]", std::to_string(v),
                        "an integer >= " + std::to_string(static_cast<int>(std::ceil(t.n * 27 / (t.radius * t.radius * t.radius)))),
                        "R = tradeoff.radius (N/tradeoff.n)^(1/3) = " + num(r) + " d is below 3 d");
  }
}

// ---- Fields a study replaces ------------------------------------------------------------------

// A layer (a --config file or one --set) may not give a value to a field the study takes from
// a field of its own instead (the tradeoff's packing.n is tradeoff.n): it would be checked and
// then ignored. A --set names the field on purpose and is refused whatever its value; a file
// may repeat the preset's value, since a saved result's config holds every field and must
// load again, but not change it.
void refuseReplaced(const std::string& study, const json& layer, const json* preset) {
  const unsigned bit = studyBit(study);
  for (const ConfigField& f : configFields()) {
    if (!(f.replacedIn & bit)) continue;
    const json* v = lookup(layer, f);
    if (!v) continue;
    const json* kept = preset ? lookup(*preset, f) : nullptr;
    if (kept && *v == *kept) continue;
    throw ConfigError(f.key, valueText(*v),
                      kept ? "absent or the preset's " + valueText(*kept) + " for study " + study
                           : "left unset for study " + study,
                      "not used by study " + study + ": " + f.replacedBy);
  }
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

}  // namespace

// ---- ConfigError -----------------------------------------------------------------------------

ConfigError::ConfigError(std::string field_, std::string value_, std::string allowed_,
                         std::string problem_)
    : std::runtime_error("config error: " + field_ + " = " + value_ + ": " +
                         (problem_.empty() ? "" : problem_ + "; ") + "must be " + allowed_),
      field(std::move(field_)),
      value(std::move(value_)),
      allowed(std::move(allowed_)),
      problem(std::move(problem_)) {}

// ---- JSON <-> StudyConfig --------------------------------------------------------------------

json toJson(const StudyConfig& c) {
  json out = json::object();
  for (const ConfigField& f : configFields()) {
    if (!inJsonOf(f, c.study)) continue;
    const std::string section = sectionOf(f);
    (section.empty() ? out : out[section])[nameOf(f)] = valueOf(f, c);
  }
  return out;
}

StudyConfig fromJson(const json& j) {
  if (!j.is_object()) throw ConfigError("config", valueText(j), "a JSON object");
  StudyConfig c;
  // The table lists the top-level fields first, then each section's together: a section's
  // unknown keys are refused when the next one begins, the top level's at the end.
  std::vector<std::string> topKeys, sectionKeys;
  std::string section;
  const json* object = &j;
  auto finishSection = [&] {
    if (!section.empty() && object) refuseUnknownKeys(*object, section, sectionKeys);
  };
  for (const ConfigField& f : configFields()) {
    if (sectionOf(f) != section) {
      finishSection();
      section = sectionOf(f);
      sectionKeys.clear();
      object = &j;
      if (!section.empty()) {
        topKeys.push_back(section);
        const auto it = j.find(section);
        object = it == j.end() ? nullptr : &*it;
        if (object && !object->is_object()) refuse(section, *object, "an object");
        if (object && section == "tradeoff" && c.study != "tradeoff")
          throw ConfigError("tradeoff", "{...}", "absent unless study is \"tradeoff\"",
                            "study " + jsonText(c.study) + " has no tradeoff grid");
      }
    }
    (section.empty() ? topKeys : sectionKeys).push_back(nameOf(f));
    if (!object) continue;
    const auto v = object->find(nameOf(f));
    if (v != object->end()) std::visit(FieldReader(f.key, *v, f.range), f.ref(c));
  }
  finishSection();
  refuseUnknownKeys(j, "", topKeys);
  return c;
}

void validate(const StudyConfig& c) {
  validateStudyAndPreset(c);
  // Every value the study's JSON holds is in its range, read or not: a result never records
  // a config that could not be run.
  // (The accessor only forms a pointer, and RangeCheck only reads through it.)
  for (const ConfigField& f : configFields()) {
    if (inJsonOf(f, c.study)) std::visit(RangeCheck(f), f.ref(const_cast<StudyConfig&>(c)));
  }
  validateModelRules(c.model);
  validateMeasureRules(c.measure, c.model.dt);
  if (c.study == "tradeoff") validateTradeoffRules(c.tradeoff, c.model);
  else validateSweepRules(c.sweep, c.study);
  validateResources(c);
}

// ---- Layering --------------------------------------------------------------------------------

void mergeInto(json& base, const json& overlay) {
  if (base.is_object() && overlay.is_object()) {
    for (auto it = overlay.begin(); it != overlay.end(); ++it) mergeInto(base[it.key()], *it);
    return;
  }
  base = overlay;
}

json loadConfigFile(const std::string& path) {
  const std::string allowed = "a readable file holding a JSON object";
  const std::string shown = jsonText(path);
  // A directory opens as a stream and then throws std::ios_failure on reading; a FIFO or a
  // device would block or never end: only a regular file of sane size is read.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw ConfigError("--config", shown, allowed, "cannot open the file: " + (ec ? ec.message() : "no such file"));
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError("--config", shown, allowed,
                      std::filesystem::is_directory(status) ? "it is a directory" : "it is not a regular file");
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxConfigBytes)
    throw ConfigError("--config", shown, "a JSON file of at most " + std::to_string(kMaxConfigBytes >> 20) + " MiB",
                      ec ? ec.message() : "it holds " + std::to_string(size) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("--config", shown, allowed, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw ConfigError("--config", shown, allowed, "cannot read the file");
  json j;
  try {
    j = parseStrictJson(text.str());
  } catch (const json::exception& e) {
    throw ConfigError("--config", shown, allowed, e.what());
  } catch (const JsonStructureError& e) {
    throw ConfigError("--config", shown, "a JSON object without duplicate keys, nested at most " +
                      std::to_string(kMaxJsonDepth) + " deep", e.what());
  }
  if (!j.is_object()) {
    throw ConfigError("--config", shown, allowed, std::string("the file holds a JSON ") + j.type_name());
  }
  return j;
}

json mergeFile(const json& base, const std::string& path) {
  json merged = base;
  mergeInto(merged, loadConfigFile(path));
  return merged;
}

void applySet(json& cfg, const std::string& assignment) {
  const std::string form = "of the form key.path=value, e.g. packing.n=500";
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw ConfigError("--set", jsonText(assignment), form, "missing '='");
  }
  const std::string path = trim(assignment.substr(0, eq));
  const std::string text = trim(assignment.substr(eq + 1));
  if (path.empty()) throw ConfigError("--set", jsonText(assignment), form, "empty key");
  json value;
  try {
    value = parseStrictJson(text);
  } catch (const json::exception&) {
    value = text;  // not JSON: a bare word such as hertz
  } catch (const JsonStructureError& e) {
    throw ConfigError("--set", jsonText(assignment),
                      "a value without duplicate keys, nested at most " + std::to_string(kMaxJsonDepth) + " deep",
                      "in the value for " + path + ": " + e.what());
  }

  // The schema is the shape of a full config; the defaults are only there to give it keys.
  // (as the tradeoff study's, the only one with every section).
  static const json schema = [] {
    StudyConfig all;
    all.study = "tradeoff";
    return toJson(all);
  }();
  const json* level = &schema;
  json overlay;
  json* slot = &overlay;
  std::string prefix;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
    const std::string field = prefix.empty() ? key : prefix + "." + key;
    if (!level->is_object()) {
      throw ConfigError(field, valueText(value), "a path ending at " + prefix,
                        prefix + " is a " + level->type_name() + ", it has no keys");
    }
    auto it = level->find(key);
    if (it == level->end()) {
      throw ConfigError(field, valueText(value), keysOf(*level), "unknown key");
    }
    level = &*it;
    slot = &(*slot)[key];
    prefix = field;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *slot = std::move(value);
  mergeInto(cfg, overlay);
}

ResolvedConfig resolveConfig(const std::string& study, const std::string& preset,
                             const std::string& configFile,
                             const std::vector<std::string>& sets) {
  json j = toJson(presetConfig(study, preset));

  // The study and preset are chosen on the command line; a layer may repeat them (a saved
  // result's config can be fed back in) but not change them behind the preset's back.
  auto requireSame = [&](const char* where) {
    if (j.at("study") != study) {
      throw ConfigError("study", valueText(j.at("study")), jsonText(study),
                        std::string(where) + " names another study than the command line");
    }
    if (j.at("preset") != preset) {
      throw ConfigError("preset", valueText(j.at("preset")), jsonText(preset),
                        std::string(where) + " names another preset than the command line");
    }
  };
  const json presetJson = j;
  if (!configFile.empty()) {
    const json file = loadConfigFile(configFile);
    mergeInto(j, file);
    requireSame("the config file");
    refuseReplaced(study, file, &presetJson);
  }
  std::vector<json> overlays;
  for (const std::string& s : sets) {
    overlays.push_back(json::object());
    applySet(overlays.back(), s);
    mergeInto(j, overlays.back());
  }
  requireSame("--set");
  for (const json& overlay : overlays) refuseReplaced(study, overlay, nullptr);

  ResolvedConfig out;
  out.config = fromJson(j);
  validate(out.config);
  out.json = toJson(out.config);
  return out;
}

}  // namespace silodem::studies
