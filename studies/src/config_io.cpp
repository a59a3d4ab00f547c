// StudyConfig <-> JSON, range checks, and the preset -> file -> --set layering.
// The parser is strict on purpose: a misspelt key silently keeping its default would run a
// different study from the one the user asked for, possibly for hours.
#include "silodem/studies/config_io.h"

#include "config_text.h"
#include "silodem/studies/config_bounds.h"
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
// Integer ranges, named once: the reader words a value beyond int with them.
constexpr int kMaxGrains = 10000000, kMaxZetaBins = 1000, kMaxReplicas = 100, kMaxThreads = 256;
// Stiffnesses beyond this need dt below 1e-6 tau (k_n = 2e5 runs at 1e-4): no run could
// finish, and near 1e308 omega_0 overflows to infinity and the dt limit to 0.
constexpr double kMaxStiffness = 1e12;
// A config is a few kB; a file of many MB is not one (and would be read whole).
constexpr uintmax_t kMaxConfigBytes = 16u << 20;

// Long values (a whole object under a misspelt key) would drown the message.
std::string valueText(const json& v) {
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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

const char* lawName(NormalLaw law) { return law == NormalLaw::Hertz ? "hertz" : "hooke"; }

// ---- Strict reading of one JSON object --------------------------------------------------------

// Reads the keys of one object into struct fields. Every key asked for is remembered, present
// or not, so finish() knows the allowed set without a second list that could drift.
class Reader {
 public:
  Reader(const json& object, std::string path) : j_(object), path_(std::move(path)) {}

  void number(const char* key, double& out) {
    if (const json* v = find(key)) {
      if (!v->is_number()) fail(key, *v, "a number");
      out = v->get<double>();
    }
  }

  // lo and hi only word the message for a value that does not fit an int: the range check
  // in validate() is what refuses values between them.
  void integer(const char* key, int& out, int lo = INT_MIN, int hi = INT_MAX) {
    if (const json* v = find(key)) {
      int64_t i = 0;
      if (!asInt64(*v, i)) fail(key, *v, "an integer");
      if (i < INT_MIN || i > INT_MAX) {
        fail(key, *v, "an integer between " + num(lo) + " and " + num(hi));
      }
      out = static_cast<int>(i);
    }
  }

  void unsignedInteger(const char* key, uint64_t& out) {
    const char* allowed = "an integer >= 0 and < 2^64";
    if (const json* v = find(key)) {
      if (v->is_number_unsigned()) {
        out = v->get<uint64_t>();
      } else if (v->is_number_integer()) {
        fail(key, *v, allowed);  // a signed integer in nlohmann::json is negative here
      } else if (v->is_number_float()) {
        const double d = v->get<double>();
        // Doubles are exact integers only up to 2^53; beyond that a seed would silently change.
        if (!(d >= 0 && d <= 9007199254740992.0 && d == std::floor(d))) fail(key, *v, allowed);
        out = static_cast<uint64_t>(d);
      } else {
        fail(key, *v, allowed);
      }
    }
  }

  void text(const char* key, std::string& out) {
    if (const json* v = find(key)) {
      if (!v->is_string()) fail(key, *v, "a string");
      out = v->get<std::string>();
    }
  }

  void law(const char* key, NormalLaw& out) {
    if (const json* v = find(key)) {
      if (*v == "hooke") {
        out = NormalLaw::Hooke;
      } else if (*v == "hertz") {
        out = NormalLaw::Hertz;
      } else {
        fail(key, *v, "one of \"hooke\", \"hertz\"");
      }
    }
  }

  void numbers(const char* key, std::vector<double>& out) {
    list(key, out, "a number", [](const json& e, double& x) {
      if (!e.is_number()) return false;
      x = e.get<double>();
      return true;
    });
  }

  void integers(const char* key, std::vector<int>& out) {
    list(key, out, "an integer", [](const json& e, int& x) {
      int64_t i = 0;
      if (!asInt64(e, i) || i < INT_MIN || i > INT_MAX) return false;
      x = static_cast<int>(i);
      return true;
    });
  }

  void boolean(const char* key, bool& out) {
    if (const json* v = find(key)) {
      if (!v->is_boolean()) fail(key, *v, "true or false");
      out = v->get<bool>();
    }
  }

  template <class ReadFields>
  void object(const char* key, ReadFields&& read) {
    if (const json* v = find(key)) {
      if (!v->is_object()) fail(key, *v, "an object");
      Reader sub(*v, at(key));
      read(sub);
      sub.finish();
    }
  }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (std::find(known_.begin(), known_.end(), it.key()) == known_.end()) {
        throw ConfigError(at(it.key()), valueText(it.value()), "one of " + join(known_),
                          "unknown key");
      }
    }
  }

 private:
  // An array whose every element `convert` accepts; the first it refuses is named with its index.
  template <class T, class Convert>
  void list(const char* key, std::vector<T>& out, const std::string& element, Convert convert) {
    if (const json* v = find(key)) {
      if (!v->is_array()) fail(key, *v, "an array of " + element.substr(element.find(' ') + 1) + "s");
      std::vector<T> values(v->size());
      for (size_t i = 0; i < v->size(); ++i)
        if (!convert((*v)[i], values[i]))
          throw ConfigError(at(key) + "[" + std::to_string(i) + "]", valueText((*v)[i]), element);
      out = std::move(values);
    }
  }

  const json* find(const char* key) {
    known_.emplace_back(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void fail(const char* key, const json& v, const std::string& allowed) const {
    throw ConfigError(at(key), valueText(v), allowed);
  }

  // Integral floats count as integers so that "n": 5e4 works; 2.5 does not.
  static bool asInt64(const json& v, int64_t& out) {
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

  const json& j_;
  std::string path_;
  std::vector<std::string> known_;
};

// ---- Range checks ----------------------------------------------------------------------------

[[noreturn]] void fail(const std::string& field, double v, const std::string& allowed,
                       const std::string& problem = "") {
  throw ConfigError(field, valueText(v), allowed, problem);
}

void finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, v, "a finite number");
}

void greater(const std::string& field, double v, double lo) {
  finite(field, v);
  if (!(v > lo)) fail(field, v, "> " + num(lo));
}

void atLeast(const std::string& field, double v, double lo) {
  finite(field, v);
  if (!(v >= lo)) fail(field, v, ">= " + num(lo));
}

// lo < v <= hi (openLow) or lo <= v <= hi.
void within(const std::string& field, double v, double lo, double hi, bool openLow) {
  finite(field, v);
  const std::string low = (openLow ? "> " : ">= ") + num(lo);
  if (openLow ? !(v > lo) : !(v >= lo)) fail(field, v, low);
  if (!(v <= hi)) fail(field, v, low + " and <= " + num(hi));
}

void intWithin(const std::string& field, long long v, long long lo, long long hi) {
  if (v < lo) throw ConfigError(field, std::to_string(v), "an integer >= " + std::to_string(lo));
  if (v > hi) throw ConfigError(field, std::to_string(v), "an integer <= " + std::to_string(hi));
}

// Time-step limits of the Silbert law (docs/physics.md). Two masses meet in one scene: equal grains
// (m_eff = m/2) and a grain on the wall or the immobile base (m_eff = m = 1); each limit is
// taken at whichever is stricter. For Hertz the force factor sqrt(delta/d_ref) scales both the
// stiffness and the damping; it is at most max(1, sqrt(max_overlap/d_ref)) before a run stops.
void validateModel(const ModelConfig& m) {
  const ContactParams& c = m.contact;
  within("model.kn", c.kn, 0, kMaxStiffness, true);
  within("model.kt", c.kt, 0, kMaxStiffness, false);
  // Overdamping needs the least damping where omega_0 is smallest: m_eff = 1.
  const double omega0Wall = std::sqrt(c.kn);
  atLeast("model.gamma_n", c.gamma_n, 0);
  if (!(c.gamma_n < 2 * omega0Wall)) {
    fail("model.gamma_n", c.gamma_n, ">= 0 and < " + limitDown(2 * omega0Wall),
         "gamma_n >= 2 omega_0 = 2 sqrt(k_n/m) is overdamped: a grain would not bounce off "
         "the wall");
  }
  atLeast("model.gamma_t", c.gamma_t, 0);
  within("model.mu", c.mu, 0, 100, false);
  within("model.mu_wall", c.mu_wall, 0, 100, false);
  greater("model.d_ref", c.d_ref, 0);
  within("model.skin", m.skin, 0, 2, true);
  within("model.max_overlap", m.max_overlap, 0, 0.5, true);

  const double fMax =
      c.law == NormalLaw::Hertz ? std::max(1.0, std::sqrt(m.max_overlap / c.d_ref)) : 1.0;
  greater("model.dt", m.dt, 0);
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

void validatePacking(const PackingConfig& p) {
  intWithin("packing.n", p.n, 1, kMaxGrains);
  atLeast("packing.radius", p.radius, 3);  // below a few d the pile is no longer a bulk
  atLeast("packing.base_height", p.base_height, 1);
  greater("packing.pour_rate", p.pour_rate, 0);
  atLeast("packing.insert_gap", p.insert_gap, 0);
  atLeast("packing.insert_height", p.insert_height, 1);
  atLeast("packing.release_speed", p.release_speed, 0);
  greater("packing.settle_threshold", p.settle_threshold, 0);
  greater("packing.settle_max_time", p.settle_max_time, 0);
}

void validateMeasure(const MeasureConfig& m, double dt) {
  greater("measure.slab_thickness", m.slab_thickness, 0);
  greater("measure.series_interval", m.series_interval, 0);
  // Shorter than a step would still sample once a step: what was asked for cannot be had.
  if (!(m.series_interval >= dt))
    fail("measure.series_interval", m.series_interval, ">= model.dt = " + num(dt), "shorter than one time step");
  intWithin("measure.zeta_bins", m.zeta_bins, 2, kMaxZetaBins);
  atLeast("measure.dz_min_z", m.dz_min_z, 0);
  atLeast("measure.dz_top_exclude", m.dz_top_exclude, 0);
  greater("measure.dz_bin", m.dz_bin, 0);
  greater("measure.map_dr", m.map_dr, 0);
  greater("measure.map_dz", m.map_dz, 0);
  atLeast("measure.fit_top_exclude", m.fit_top_exclude, 0);
  atLeast("measure.fit_base_exclude", m.fit_base_exclude, 0);
}

void validateSweep(const SweepConfig& s, const std::string& study) {
  const bool up = study == "upward-sweep", down = study == "downward-sweep";
  if ((up || down) && s.speeds.empty()) {
    throw ConfigError("sweep.speeds", "[]", "a non-empty array of speeds for " + study);
  }
  for (size_t i = 0; i < s.speeds.size(); ++i) {
    const std::string field = "sweep.speeds[" + std::to_string(i) + "]";
    const double v = s.speeds[i];
    finite(field, v);
    if (v == 0 || std::fabs(v) > 10) fail(field, v, "nonzero and with |v| <= 10 d/tau");
    if (up && !(v > 0)) fail(field, v, "> 0 and <= 10 (upward-sweep moves the wall up)");
    if (down && !(v < 0)) fail(field, v, "< 0 and >= -10 (downward-sweep moves the wall down)");
  }
  atLeast("sweep.move_time", s.move_time, 0);
  // move_time > 0 takes over from move_distance (study_config.h).
  if (s.move_time > 0) {
    finite("sweep.move_distance", s.move_distance);
  } else if (!(s.move_distance > 0) || !std::isfinite(s.move_distance)) {
    fail("sweep.move_distance", s.move_distance, "> 0 (or set sweep.move_time > 0)");
  }
  for (size_t i = 0; i < s.snapshot_distances.size(); ++i) {
    atLeast("sweep.snapshot_distances[" + std::to_string(i) + "]", s.snapshot_distances[i], 0);
  }
  greater("sweep.relax_threshold", s.relax_threshold, 0);
  greater("sweep.relax_max_time", s.relax_max_time, 0);
}

// The grid may go past the 10-steps-per-contact rule (that is what it measures) but not past
// the stability limit, where a run only explodes.
void validateTradeoff(const TradeoffConfig& t, const ModelConfig& m) {
  intWithin("tradeoff.n", t.n, 1, kMaxGrains);
  atLeast("tradeoff.radius", t.radius, 3);
  within("tradeoff.wall_speed", t.wall_speed, 0, 10, true);
  greater("tradeoff.move_distance", t.move_distance, 0);
  greater("tradeoff.settle_threshold", t.settle_threshold, 0);
  greater("tradeoff.relax_max_time", t.relax_max_time, 0);
  const double fMax =
      m.contact.law == NormalLaw::Hertz ? std::max(1.0, std::sqrt(m.max_overlap / m.contact.d_ref)) : 1.0;
  auto stableDt = [&](double kn) { return 2 / std::sqrt(fMax * kn / 0.5); };
  auto each = [](const std::string& name, const auto& v, auto check) {
    for (size_t i = 0; i < v.size(); ++i) check(name + "[" + std::to_string(i) + "]", v[i]);
  };
  each("tradeoff.dts", t.dts, [&](const std::string& f, double dt) {
    greater(f, dt, 0);
    if (!(dt < stableDt(m.contact.kn)))
      fail(f, dt, "> 0 and < " + limitDown(stableDt(m.contact.kn)),
           "velocity Verlet is unstable above dt = 2/omega_0 at model.kn");
  });
  each("tradeoff.kns", t.kns, [&](const std::string& f, double kn) {
    greater(f, kn, 0);
    // Each k_n runs at dt scaled by sqrt(k_n0/k_n): its stability margin is the base one.
  });
  each("tradeoff.skins", t.skins, [&](const std::string& f, double v) { within(f, v, 0, 2, true); });
  each("tradeoff.settle_thresholds", t.settle_thresholds,
       [&](const std::string& f, double v) { greater(f, v, 0); });
  each("tradeoff.sizes", t.sizes, [&](const std::string& f, int v) {
    intWithin(f, v, 1, kMaxGrains);
    // R scales as N^(1/3) at a fixed aspect: it must stay a bulk (packing.radius >= 3 d).
    const double r = t.radius * std::cbrt(static_cast<double>(v) / t.n);
    if (r < 3)
      throw ConfigError(f, std::to_string(v), "an integer >= " + std::to_string(static_cast<int>(std::ceil(t.n * 27 / (t.radius * t.radius * t.radius)))),
                        "R = tradeoff.radius (N/tradeoff.n)^(1/3) = " + num(r) + " d is below 3 d");
  });
  each("tradeoff.speeds", t.speeds, [&](const std::string& f, double v) { within(f, v, 0, 10, true); });
  intWithin("tradeoff.replicas", t.replicas, 1, kMaxReplicas);
  intWithin("tradeoff.noise_replicas", t.noise_replicas, 0, kMaxReplicas);
  each("tradeoff.tolerances", t.tolerances, [&](const std::string& f, double v) { within(f, v, 0, 1, true); });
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
  const ContactParams& k = c.model.contact;
  const PackingConfig& p = c.packing;
  const MeasureConfig& m = c.measure;
  const SweepConfig& s = c.sweep;
  json out{
      {"study", c.study},
      {"preset", c.preset},
      {"threads", c.threads},
      {"checkpoint_interval", c.checkpoint_interval},
      {"progress_interval", c.progress_interval},
      {"model",
       {{"law", lawName(k.law)},
        {"kn", k.kn},
        {"kt", k.kt},
        {"gamma_n", k.gamma_n},
        {"gamma_t", k.gamma_t},
        {"mu", k.mu},
        {"mu_wall", k.mu_wall},
        {"d_ref", k.d_ref},
        {"dt", c.model.dt},
        {"skin", c.model.skin},
        {"max_overlap", c.model.max_overlap}}},
      {"packing",
       {{"n", p.n},
        {"radius", p.radius},
        {"base_height", p.base_height},
        {"seed", p.seed},
        {"pour_rate", p.pour_rate},
        {"insert_gap", p.insert_gap},
        {"insert_height", p.insert_height},
        {"release_speed", p.release_speed},
        {"settle_threshold", p.settle_threshold},
        {"settle_max_time", p.settle_max_time}}},
      {"measure",
       {{"slab_thickness", m.slab_thickness},
        {"series_interval", m.series_interval},
        {"zeta_bins", m.zeta_bins},
        {"dz_min_z", m.dz_min_z},
        {"dz_top_exclude", m.dz_top_exclude},
        {"dz_bin", m.dz_bin},
        {"map_dr", m.map_dr},
        {"map_dz", m.map_dz},
        {"fit_top_exclude", m.fit_top_exclude},
        {"fit_base_exclude", m.fit_base_exclude}}},
      {"sweep",
       {{"speeds", s.speeds},
        {"move_distance", s.move_distance},
        {"move_time", s.move_time},
        {"snapshot_distances", s.snapshot_distances},
        {"relax_threshold", s.relax_threshold},
        {"relax_max_time", s.relax_max_time}}},
  };
  // Only the tradeoff study has a grid: other studies' results do not carry an unused section.
  if (c.study == "tradeoff") {
    const TradeoffConfig& t = c.tradeoff;
    out["tradeoff"] = {{"n", t.n},
                       {"radius", t.radius},
                       {"wall_speed", t.wall_speed},
                       {"move_distance", t.move_distance},
                       {"settle_threshold", t.settle_threshold},
                       {"relax_max_time", t.relax_max_time},
                       {"dts", t.dts},
                       {"kns", t.kns},
                       {"skins", t.skins},
                       {"settle_thresholds", t.settle_thresholds},
                       {"sizes", t.sizes},
                       {"speeds", t.speeds},
                       {"replicas", t.replicas},
                       {"noise_replicas", t.noise_replicas},
                       {"seed_replica", t.seed_replica},
                       {"tolerances", t.tolerances}};
  }
  return out;
}

StudyConfig fromJson(const json& j) {
  if (!j.is_object()) throw ConfigError("config", valueText(j), "a JSON object");
  StudyConfig c;
  Reader r(j, "");
  r.text("study", c.study);
  r.text("preset", c.preset);
  r.integer("threads", c.threads, 1, kMaxThreads);
  r.number("checkpoint_interval", c.checkpoint_interval);
  r.number("progress_interval", c.progress_interval);
  r.object("model", [&](Reader& m) {
    ContactParams& k = c.model.contact;
    m.law("law", k.law);
    m.number("kn", k.kn);
    m.number("kt", k.kt);
    m.number("gamma_n", k.gamma_n);
    m.number("gamma_t", k.gamma_t);
    m.number("mu", k.mu);
    m.number("mu_wall", k.mu_wall);
    m.number("d_ref", k.d_ref);
    m.number("dt", c.model.dt);
    m.number("skin", c.model.skin);
    m.number("max_overlap", c.model.max_overlap);
  });
  r.object("packing", [&](Reader& p) {
    PackingConfig& k = c.packing;
    p.integer("n", k.n, 1, kMaxGrains);
    p.number("radius", k.radius);
    p.number("base_height", k.base_height);
    p.unsignedInteger("seed", k.seed);
    p.number("pour_rate", k.pour_rate);
    p.number("insert_gap", k.insert_gap);
    p.number("insert_height", k.insert_height);
    p.number("release_speed", k.release_speed);
    p.number("settle_threshold", k.settle_threshold);
    p.number("settle_max_time", k.settle_max_time);
  });
  r.object("measure", [&](Reader& m) {
    MeasureConfig& k = c.measure;
    m.number("slab_thickness", k.slab_thickness);
    m.number("series_interval", k.series_interval);
    m.integer("zeta_bins", k.zeta_bins, 2, kMaxZetaBins);
    m.number("dz_min_z", k.dz_min_z);
    m.number("dz_top_exclude", k.dz_top_exclude);
    m.number("dz_bin", k.dz_bin);
    m.number("map_dr", k.map_dr);
    m.number("map_dz", k.map_dz);
    m.number("fit_top_exclude", k.fit_top_exclude);
    m.number("fit_base_exclude", k.fit_base_exclude);
  });
  r.object("sweep", [&](Reader& s) {
    SweepConfig& k = c.sweep;
    s.numbers("speeds", k.speeds);
    s.number("move_distance", k.move_distance);
    s.number("move_time", k.move_time);
    s.numbers("snapshot_distances", k.snapshot_distances);
    s.number("relax_threshold", k.relax_threshold);
    s.number("relax_max_time", k.relax_max_time);
  });
  r.object("tradeoff", [&](Reader& t) {
    if (c.study != "tradeoff")
      throw ConfigError("tradeoff", "{...}", "absent unless study is \"tradeoff\"",
                        "study " + json(c.study).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                            " has no tradeoff grid");
    TradeoffConfig& k = c.tradeoff;
    t.integer("n", k.n, 1, kMaxGrains);
    t.number("radius", k.radius);
    t.number("wall_speed", k.wall_speed);
    t.number("move_distance", k.move_distance);
    t.number("settle_threshold", k.settle_threshold);
    t.number("relax_max_time", k.relax_max_time);
    t.numbers("dts", k.dts);
    t.numbers("kns", k.kns);
    t.numbers("skins", k.skins);
    t.numbers("settle_thresholds", k.settle_thresholds);
    t.integers("sizes", k.sizes);
    t.numbers("speeds", k.speeds);
    t.integer("replicas", k.replicas, 1, kMaxReplicas);
    t.integer("noise_replicas", k.noise_replicas, 0, kMaxReplicas);
    t.boolean("seed_replica", k.seed_replica);
    t.numbers("tolerances", k.tolerances);
  });
  r.finish();
  return c;
}

void validate(const StudyConfig& c) {
  const std::vector<StudyInfo> studies = listStudies();
  std::vector<std::string> names;
  const StudyInfo* study = nullptr;
  for (const StudyInfo& s : studies) {
    names.push_back(s.name);
    if (s.name == c.study) study = &s;
  }
  if (!study) throw ConfigError("study", json(c.study).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "one of " + join(names));
  names.clear();
  bool presetKnown = false;
  for (const PresetInfo& p : study->presets) {
    names.push_back(p.name);
    presetKnown = presetKnown || p.name == c.preset;
  }
  if (!presetKnown) {
    throw ConfigError("preset", json(c.preset).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "one of " + join(names),
                      "unknown preset of " + c.study);
  }
  intWithin("threads", c.threads, 1, kMaxThreads);
  greater("checkpoint_interval", c.checkpoint_interval, 0);
  greater("progress_interval", c.progress_interval, 0);
  validateModel(c.model);
  validatePacking(c.packing);
  validateMeasure(c.measure, c.model.dt);
  if (c.study == "tradeoff") validateTradeoff(c.tradeoff, c.model);
  else validateSweep(c.sweep, c.study);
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
  const std::string shown = json(path).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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
    throw ConfigError("--set", json(assignment).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), form, "missing '='");
  }
  const std::string path = trim(assignment.substr(0, eq));
  const std::string text = trim(assignment.substr(eq + 1));
  if (path.empty()) throw ConfigError("--set", json(assignment).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), form, "empty key");
  json value;
  try {
    value = parseStrictJson(text);
  } catch (const json::exception&) {
    value = text;  // not JSON: a bare word such as hertz
  } catch (const JsonStructureError& e) {
    throw ConfigError("--set", json(assignment).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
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
      throw ConfigError("study", valueText(j.at("study")), json(study).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                        std::string(where) + " names another study than the command line");
    }
    if (j.at("preset") != preset) {
      throw ConfigError("preset", valueText(j.at("preset")), json(preset).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                        std::string(where) + " names another preset than the command line");
    }
  };
  if (!configFile.empty()) {
    j = mergeFile(j, configFile);
    requireSame("the config file");
  }
  for (const std::string& s : sets) applySet(j, s);
  requireSame("--set");

  ResolvedConfig out;
  out.config = fromJson(j);
  validate(out.config);
  out.json = toJson(out.config);
  return out;
}

}  // namespace silodem::studies
