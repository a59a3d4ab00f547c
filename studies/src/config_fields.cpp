// The table of config fields (config_fields.h) and the few questions asked of it.
#include "silodem/studies/config_fields.h"

#include <algorithm>
#include <type_traits>

#include "config_text.h"

namespace silodem::studies {

namespace {

using detail::num;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Integer ranges. A bound on the grain count is also a bound on memory (config_bounds.h
// bounds the whole scene more tightly).
constexpr int kMaxGrains = 10000000, kMaxZetaBins = 1000, kMaxReplicas = 100, kMaxThreads = 256;
// Stiffnesses beyond this need dt below 1e-6 tau (k_n = 2e5 runs at 1e-4): no run could
// finish, and near 1e308 omega_0 overflows to infinity and the dt limit to 0.
constexpr double kMaxStiffness = 1e12;

// The ranges by how they read: gt(0) is "> 0", geLe(0, 100) is ">= 0 and <= 100".
constexpr FieldRange gt(double lo) { return {lo, true, kInf}; }
constexpr FieldRange ge(double lo) { return {lo, false, kInf}; }
constexpr FieldRange gtLe(double lo, double hi) { return {lo, true, hi}; }
constexpr FieldRange geLe(double lo, double hi) { return {lo, false, hi}; }
constexpr FieldRange anyFinite() { return {}; }

// Who reads what: the wall studies take time series and displacements; a pour measures only
// its packing; the sweep section is the two sweeps' own (the tradeoff replaces all of it, see
// tradeoff.cpp's Runner::baseConfig); the grid is the tradeoff's.
constexpr unsigned kWallStudies = kStudyUpward | kStudyDownward | kStudyTradeoff;
constexpr unsigned kSweeps = kStudyUpward | kStudyDownward;

const std::vector<ConfigField> kFields = {
    // ---- top level
    {"study", [](StudyConfig& c) -> FieldRef { return &c.study; }, "", {}, kStudyAll,
     "the study to run: pour, upward-sweep, downward-sweep or tradeoff (chosen on the command line)",
     "one of the studies of `silodem list`; a --config file or --set may repeat the command line's, not change it"},
    {"preset", [](StudyConfig& c) -> FieldRef { return &c.preset; }, "", {}, kStudyAll,
     "the preset the other fields start from: quick, paper, tiny or paper-geometry (chosen on the command line)",
     "a preset of the study; a --config file or --set may repeat the command line's, not change it"},
    {"threads", [](StudyConfig& c) -> FieldRef { return &c.threads; }, "", geLe(1, kMaxThreads), kStudyAll,
     "OpenMP threads of the engine"},
    {"replicas_at_once", [](StudyConfig& c) -> FieldRef { return &c.replicas_at_once; }, "", geLe(1, kMaxReplicas),
     kStudyPour | kSweeps,
     "the most replicas run side by side: min(replicas_at_once, packing.replicas, threads) run at once, sharing the "
     "threads (one replica a core needs no barrier between threads); 1 runs them one after the other"},
    {"checkpoint_interval", [](StudyConfig& c) -> FieldRef { return &c.checkpoint_interval; }, "s", gt(0),
     kStudyPour | kSweeps,
     "wall-clock time between checkpoints (a tradeoff keeps none: it continues from its result.json)"},
    {"progress_interval", [](StudyConfig& c) -> FieldRef { return &c.progress_interval; }, "s", gt(0), kStudyAll,
     "wall-clock time between progress lines"},

    // ---- model: the material and the numerics
    {"model.law", [](StudyConfig& c) -> FieldRef { return &c.model.contact.law; }, "", {}, kStudyAll,
     "normal contact law: hooke (linear spring) or hertz (stiffness and damping times sqrt(delta/d_ref))"},
    {"model.kn", [](StudyConfig& c) -> FieldRef { return &c.model.contact.kn; }, "mg/d", gtLe(0, kMaxStiffness),
     kStudyAll, "normal spring stiffness k_n"},
    {"model.kt", [](StudyConfig& c) -> FieldRef { return &c.model.contact.kt; }, "mg/d", geLe(0, kMaxStiffness),
     kStudyAll, "tangential spring stiffness k_t (the paper's is 2/7 k_n)",
     "stable at model.dt: dt <= 2/omega_t, omega_t = sqrt(3.5 k_t/m_eff), m_eff = 1/2"},
    {"model.gamma_n", [](StudyConfig& c) -> FieldRef { return &c.model.contact.gamma_n; }, "sqrt(g/d)", ge(0),
     kStudyAll, "normal damping gamma_n",
     "< 2 sqrt(model.kn): an overdamped grain would not bounce off the wall"},
    {"model.gamma_t", [](StudyConfig& c) -> FieldRef { return &c.model.contact.gamma_t; }, "sqrt(g/d)", ge(0),
     kStudyAll, "tangential damping gamma_t"},
    {"model.mu", [](StudyConfig& c) -> FieldRef { return &c.model.contact.mu; }, "1", geLe(0, 100), kStudyAll,
     "grain-grain friction coefficient"},
    {"model.mu_wall", [](StudyConfig& c) -> FieldRef { return &c.model.contact.mu_wall; }, "1", geLe(0, 100),
     kStudyAll, "grain-wall (and grain-floor) friction coefficient"},
    {"model.d_ref", [](StudyConfig& c) -> FieldRef { return &c.model.contact.d_ref; }, "d", gt(0), kStudyAll,
     "reference length of the Hertz factor sqrt(delta/d_ref)"},
    {"model.dt", [](StudyConfig& c) -> FieldRef { return &c.model.dt; }, "tau", gt(0), kStudyAll,
     "time step of the velocity Verlet integration",
     "<= 2/omega_0 (velocity Verlet's stability; omega_0 = sqrt(k_n/m_eff), m_eff = 1/2, with the Hertz factor at "
     "model.max_overlap) and <= t_c/10 (at least 10 steps per contact)"},
    {"model.skin", [](StudyConfig& c) -> FieldRef { return &c.model.skin; }, "d", gtLe(0, 2), kStudyAll,
     "neighbour-list skin"},
    {"model.max_overlap", [](StudyConfig& c) -> FieldRef { return &c.model.max_overlap; }, "d", gtLe(0, 0.5),
     kStudyAll, "an overlap beyond this stops a run as numerically wrong (exit code 3)"},

    // ---- packing: how the initial packing is poured (method P1)
    {"packing.n", [](StudyConfig& c) -> FieldRef { return &c.packing.n; }, "", geLe(1, kMaxGrains),
     kStudyPour | kSweeps, "mobile grains poured", nullptr, kStudyTradeoff, "its scene size is tradeoff.n"},
    {"packing.radius", [](StudyConfig& c) -> FieldRef { return &c.packing.radius; }, "d", ge(3),
     kStudyPour | kSweeps, "cylinder radius R (below 3 d a pile is no longer a bulk)", nullptr, kStudyTradeoff,
     "its cylinder radius is tradeoff.radius"},
    {"packing.base_height", [](StudyConfig& c) -> FieldRef { return &c.packing.base_height; }, "d", ge(1),
     kStudyAll, "thickness of the rough immobile base"},
    {"packing.seed", [](StudyConfig& c) -> FieldRef { return &c.packing.seed; }, "", {}, kStudyAll,
     "random seed of the pour"},
    {"packing.replicas", [](StudyConfig& c) -> FieldRef { return &c.packing.replicas; }, "",
     geLe(1, kMaxReplicas), kStudyPour | kSweeps,
     "independent packings (seeds seed .. seed + replicas - 1), each through every wall program; the summary "
     "gives means and standard errors over them",
     nullptr, kStudyTradeoff, "its replicas are tradeoff.replicas"},
    {"packing.pour_rate", [](StudyConfig& c) -> FieldRef { return &c.packing.pour_rate; }, "1/tau", gt(0),
     kStudyAll, "grains inserted per tau at R = 5 d, scaled with the cross-section"},
    {"packing.insert_gap", [](StudyConfig& c) -> FieldRef { return &c.packing.insert_gap; }, "d", ge(0),
     kStudyAll, "gap between the estimated free surface and the insertion region"},
    {"packing.insert_height", [](StudyConfig& c) -> FieldRef { return &c.packing.insert_height; }, "d", ge(1),
     kStudyAll, "height of the insertion region"},
    {"packing.release_speed", [](StudyConfig& c) -> FieldRef { return &c.packing.release_speed; }, "d/tau", ge(0),
     kStudyAll, "downward speed of the inserted grains"},
    {"packing.settle_threshold", [](StudyConfig& c) -> FieldRef { return &c.packing.settle_threshold; }, "mgd",
     gt(0), kStudyPour | kSweeps, "kinetic energy per grain at which the packing counts as settled", nullptr,
     kStudyTradeoff, "it settles to tradeoff.settle_threshold"},
    {"packing.settle_max_time", [](StudyConfig& c) -> FieldRef { return &c.packing.settle_max_time; }, "tau",
     gt(0), kStudyAll, "time after the last insertion to settle in before the study fails"},

    // ---- measure: what each snapshot and each run measures
    {"measure.slab_thickness", [](StudyConfig& c) -> FieldRef { return &c.measure.slab_thickness; }, "d", gt(0),
     kStudyAll, "slab thickness of the stress profile sigma_zz(z)"},
    {"measure.series_interval", [](StudyConfig& c) -> FieldRef { return &c.measure.series_interval; }, "tau",
     gt(0), kWallStudies, "time between the time-series samples of a wall run", ">= model.dt"},
    {"measure.zeta_bins", [](StudyConfig& c) -> FieldRef { return &c.measure.zeta_bins; }, "",
     geLe(2, kMaxZetaBins), kStudyAll, "bins of the friction mobilisation histograms, zeta = f_t/(mu f_n)"},
    {"measure.dz_min_z", [](StudyConfig& c) -> FieldRef { return &c.measure.dz_min_z; }, "d", ge(0),
     kWallStudies, "displacement statistics only for grains starting above this height"},
    {"measure.dz_top_exclude", [](StudyConfig& c) -> FieldRef { return &c.measure.dz_top_exclude; }, "d", ge(0),
     kWallStudies, "depth below the free surface z_0 left out of the displacement statistics"},
    {"measure.dz_bin", [](StudyConfig& c) -> FieldRef { return &c.measure.dz_bin; }, "d", gt(0), kWallStudies,
     "bin width of the delta-z histogram"},
    {"measure.map_dr", [](StudyConfig& c) -> FieldRef { return &c.measure.map_dr; }, "d", gt(0), kWallStudies,
     "radial bin of the (r, z) map of delta z"},
    {"measure.map_dz", [](StudyConfig& c) -> FieldRef { return &c.measure.map_dz; }, "d", gt(0), kWallStudies,
     "vertical bin of the (r, z) map of delta z"},
    {"measure.fit_top_exclude", [](StudyConfig& c) -> FieldRef { return &c.measure.fit_top_exclude; }, "d", ge(0),
     kStudyAll, "depth below the top left out of the stress-profile fits"},
    {"measure.fit_base_exclude", [](StudyConfig& c) -> FieldRef { return &c.measure.fit_base_exclude; }, "d",
     ge(0), kStudyAll, "height above the base left out of the stress-profile fits"},
    {"measure.cg_width", [](StudyConfig& c) -> FieldRef { return &c.measure.cg_width; }, "d", ge(0),
     kStudyPour | kSweeps,
     "width w of the Gaussian that coarse-grains the packing, start, stop and relaxed snapshots into (r, z) fields "
     "of density, stress and zeta; 0: none"},
    {"measure.cg_spacing", [](StudyConfig& c) -> FieldRef { return &c.measure.cg_spacing; }, "d", gt(0),
     kStudyPour | kSweeps,
     "grid step in r and z of the coarse-grained fields", "<= measure.cg_width"},
    {"measure.cg_moving", [](StudyConfig& c) -> FieldRef { return &c.measure.cg_moving; }, "", {}, kWallStudies,
     "also coarse-grain the snapshots taken while the wall moves (sweep.snapshot_distances)"},

    // ---- sweep: the wall movements of the two sweeps, each speed from the same packing
    {"sweep.speeds", [](StudyConfig& c) -> FieldRef { return &c.sweep.speeds; }, "d/tau", anyFinite(), kSweeps,
     "wall speeds, signed (+ up): one run each",
     "not empty; each nonzero with |v| <= 10, > 0 for upward-sweep and < 0 for downward-sweep", kStudyTradeoff,
     "its wall speed is tradeoff.wall_speed (and its grid tradeoff.speeds)"},
    {"sweep.move_distance", [](StudyConfig& c) -> FieldRef { return &c.sweep.move_distance; }, "d", anyFinite(),
     kSweeps, "distance |Delta z| the wall moves at each speed", "> 0 unless sweep.move_time > 0", kStudyTradeoff,
     "it moves the wall tradeoff.move_distance"},
    {"sweep.move_time", [](StudyConfig& c) -> FieldRef { return &c.sweep.move_time; }, "tau", ge(0), kSweeps,
     "if > 0, the wall moves this long at each speed instead of sweep.move_distance", nullptr, kStudyTradeoff,
     "it moves the wall tradeoff.move_distance"},
    {"sweep.snapshot_distances", [](StudyConfig& c) -> FieldRef { return &c.sweep.snapshot_distances; }, "d", ge(0),
     kSweeps, "wall travel |Delta z| at which a snapshot is taken while moving",
     "each below the longest wall movement of the sweep", kStudyTradeoff,
     "it takes its snapshot at 0.3 tradeoff.move_distance"},
    {"sweep.relax_threshold", [](StudyConfig& c) -> FieldRef { return &c.sweep.relax_threshold; }, "mgd", gt(0),
     kSweeps, "kinetic energy per grain at which the relaxation after the move ends", nullptr, kStudyTradeoff,
     "it relaxes to tradeoff.settle_threshold"},
    {"sweep.relax_max_time", [](StudyConfig& c) -> FieldRef { return &c.sweep.relax_max_time; }, "tau", gt(0),
     kSweeps, "longest relaxation after the move", nullptr, kStudyTradeoff,
     "it relaxes for at most tradeoff.relax_max_time"},

    // ---- tradeoff: one small scene over a grid of settings, one varied at a time
    {"tradeoff.n", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.n; }, "", geLe(1, kMaxGrains),
     kStudyTradeoff, "mobile grains of the base scene"},
    {"tradeoff.radius", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.radius; }, "d", ge(3), kStudyTradeoff,
     "cylinder radius R of the base scene"},
    {"tradeoff.wall_speed", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.wall_speed; }, "d/tau",
     gtLe(0, 10), kStudyTradeoff, "upward wall speed of the base setting"},
    {"tradeoff.move_distance", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.move_distance; }, "d", gt(0),
     kStudyTradeoff, "distance the wall moves in every run"},
    {"tradeoff.settle_threshold", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.settle_threshold; }, "mgd",
     gt(0), kStudyTradeoff, "kinetic energy per grain at which the packing and each relaxation count as settled"},
    {"tradeoff.relax_max_time", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.relax_max_time; }, "tau",
     gt(0), kStudyTradeoff, "longest relaxation after the move"},
    {"tradeoff.dts", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.dts; }, "tau", gt(0), kStudyTradeoff,
     "grid of time steps", "each < 2/omega_0 at model.kn (velocity Verlet's stability)"},
    {"tradeoff.kns", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.kns; }, "mg/d", gt(0), kStudyTradeoff,
     "grid of normal stiffnesses; k_t, the dampings and dt are scaled along"},
    {"tradeoff.skins", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.skins; }, "d", gtLe(0, 2),
     kStudyTradeoff, "grid of neighbour-list skins"},
    {"tradeoff.settle_thresholds", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.settle_thresholds; }, "mgd",
     gt(0), kStudyTradeoff, "grid of settling thresholds"},
    {"tradeoff.sizes", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.sizes; }, "", geLe(1, kMaxGrains),
     kStudyTradeoff, "grid of grain counts N, the radius scaled as N^(1/3)",
     "each keeps R = tradeoff.radius (N/tradeoff.n)^(1/3) >= 3 d"},
    {"tradeoff.speeds", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.speeds; }, "d/tau", gtLe(0, 10),
     kStudyTradeoff, "grid of upward wall speeds"},
    {"tradeoff.replicas", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.replicas; }, "",
     geLe(1, kMaxReplicas), kStudyTradeoff,
     "runs per setting, each from its packing nudged by 1e-9 d (the first un-nudged)"},
    {"tradeoff.noise_replicas", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.noise_replicas; }, "",
     geLe(0, kMaxReplicas), kStudyTradeoff,
     "extra runs of the base setting from nudged packings, for the noise of one run when replicas = 1"},
    {"tradeoff.seed_replica", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.seed_replica; }, "", {},
     kStudyTradeoff, "also run the base setting from a pour with packing.seed + 1"},
    {"tradeoff.tolerances", [](StudyConfig& c) -> FieldRef { return &c.tradeoff.tolerances; }, "1", gtLe(0, 1),
     kStudyTradeoff, "relative errors that recommendations are made for"},
};

// The types whose values (or elements) a FieldRange bounds.
template <class T>
constexpr bool kHasRange = std::is_same_v<T, int> || std::is_same_v<T, double> ||
                           std::is_same_v<T, std::vector<int>> || std::is_same_v<T, std::vector<double>>;

}  // namespace

unsigned studyBit(const std::string& study) {
  if (study == "pour") return kStudyPour;
  if (study == "upward-sweep") return kStudyUpward;
  if (study == "downward-sweep") return kStudyDownward;
  if (study == "tradeoff") return kStudyTradeoff;
  return 0;
}

const std::vector<ConfigField>& configFields() { return kFields; }

const ConfigField* findField(const std::string& key) {
  const auto it = std::find_if(kFields.begin(), kFields.end(), [&](const ConfigField& f) { return key == f.key; });
  return it == kFields.end() ? nullptr : &*it;
}

std::string sectionOf(const ConfigField& field) {
  const std::string key = field.key;
  const size_t dot = key.find('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}

std::string nameOf(const ConfigField& field) {
  const std::string key = field.key;
  return key.substr(key.find('.') + 1);  // npos + 1 == 0: the whole key
}

bool inJsonOf(const ConfigField& field, const std::string& study) {
  return sectionOf(field) != "tradeoff" || study == "tradeoff";
}

std::string typeText(const ConfigField& field) {
  StudyConfig scratch;
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, int>) return "integer";
        else if constexpr (std::is_same_v<T, double>) return "number";
        else if constexpr (std::is_same_v<T, uint64_t>) return "integer, 0 to 2^64 - 1";
        else if constexpr (std::is_same_v<T, bool>) return "true or false";
        else if constexpr (std::is_same_v<T, std::string>) return "string";
        else if constexpr (std::is_same_v<T, NormalLaw>) return "\"hooke\" or \"hertz\"";
        else if constexpr (std::is_same_v<T, std::vector<double>>) return "list of numbers";
        else return "list of integers";
      },
      field.ref(scratch));
}

std::string rangeText(const ConfigField& field) {
  StudyConfig scratch;
  const FieldRange& r = field.range;
  return std::visit(
      [&](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (kHasRange<T>) {
          std::string s;
          if (r.lo > -kInf) s = (r.loOpen ? "> " : ">= ") + num(r.lo);
          if (r.hi < kInf) s += (s.empty() ? "<= " : " and <= ") + num(r.hi);
          return s.empty() ? "finite" : s;
        } else {
          return "";
        }
      },
      field.ref(scratch));
}

nlohmann::json valueOf(const ConfigField& field, const StudyConfig& config) {
  // The accessor only forms a pointer into the config; reading through it writes nothing.
  return std::visit(
      [](const auto* p) -> nlohmann::json {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
        if constexpr (std::is_same_v<T, NormalLaw>) return *p == NormalLaw::Hertz ? "hertz" : "hooke";
        else return *p;
      },
      field.ref(const_cast<StudyConfig&>(config)));
}

}  // namespace silodem::studies
