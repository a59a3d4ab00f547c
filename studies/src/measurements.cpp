// Measurements on a packing state; see measurements.h for the definitions and docs/physics.md for
// where they come from.
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/measurements.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace silodem::studies {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Below this distance from the axis a particle has no usable radial direction.
constexpr double kAxisEpsilon = 1e-9;

std::string num(double v) { return formatNumber(v, 10); }

[[noreturn]] void badOption(const std::string& field, double value, const std::string& allowed) {
  throw std::invalid_argument(field + " = " + num(value) + " is out of range (allowed: " +
                              allowed + ")");
}

void requirePositive(const char* field, double v) {
  if (!(v > 0) || !std::isfinite(v)) badOption(field, v, "finite and > 0");
}
void requireFinite(const char* field, double v) {
  if (!std::isfinite(v)) badOption(field, v, "finite");
}

bool isWall(ContactKind k) { return k != ContactKind::Pair; }

double radialDistance(Vec3 p) { return std::hypot(p.x, p.y); }

// (b . e_r)(F . e_r) with e_r at position p; on the axis, the mean of the xx and yy terms,
// i.e. the average over all horizontal directions.
double radialProduct(Vec3 b, Vec3 f, Vec3 p) {
  double r = radialDistance(p);
  if (r < kAxisEpsilon) return 0.5 * (b.x * f.x + b.y * f.y);
  double ex = p.x / r, ey = p.y / r;
  return (b.x * ex + b.y * ey) * (f.x * ex + f.y * ey);
}

// Gauss-Legendre nodes and weights on [-1, 1], by Newton's method on P_n.
struct GaussLegendre {
  static constexpr int kOrder = 32;
  std::array<double, kOrder> x{}, w{};
  GaussLegendre() {
    const int n = kOrder;
    for (int i = 0; i < (n + 1) / 2; ++i) {
      double t = std::cos(kPi * (i + 0.75) / (n + 0.5));
      double dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = t;
        for (int k = 2; k <= n; ++k) {
          double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (t * p1 - p0) / (t * t - 1);
        double step = p1 / dp;
        t -= step;
        if (std::abs(step) < 1e-16) break;
      }
      x[i] = -t;
      x[n - 1 - i] = t;
      w[i] = w[n - 1 - i] = 2 / ((1 - t * t) * dp * dp);
    }
  }
};
const GaussLegendre& gaussLegendre() {
  static const GaussLegendre rule;
  return rule;
}

// Area of a circular segment of a disk of radius r cut off by a chord at sagitta t (the
// segment's height, 0 <= t <= 2r): r^2 (phi - sin phi) / 2 with phi the central angle.
// The series keeps thin segments accurate, where phi - sin phi would cancel.
double segmentArea(double r, double t) {
  t = std::clamp(t, 0.0, 2 * r);
  double c = std::sqrt(t * (2 * r - t));  // half the chord
  double phi = 2 * std::atan2(c, r - t);
  double f;
  if (phi < 0.3) {
    double p2 = phi * phi, term = phi * p2 / 6;  // phi^3 / 3!
    f = 0;
    for (int k = 0; k < 6; ++k) {
      f += term;
      term *= -p2 / ((2 * k + 4) * (2 * k + 5));
    }
  } else {
    f = phi - std::sin(phi);
  }
  return 0.5 * r * r * f;
}

// Area of the intersection of a disk of radius s whose centre is at distance rho from the
// origin with the disk of radius R about the origin: the two segments on either side of the
// common chord. The sagittas are written with D = rho - R so that a wide cylinder (R >> s)
// loses no precision.
double diskIntersectionArea(double s, double rho, double R) {
  if (s <= 0 || R <= 0) return 0;
  if (rho >= R + s) return 0;
  if (rho <= R - s) return kPi * s * s;
  if (rho <= s - R) return kPi * R * R;
  const double D = rho - R;
  const double tBig = (s - D) * (s + D) / (2 * rho);        // R - (chord distance from origin)
  const double tSmall = (s - D) * (R + rho - s) / (2 * rho);  // s - (chord distance from centre)
  return segmentArea(R, tBig) + segmentArea(s, tSmall);
}

}  // namespace

SnapshotView makeSnapshotView(const ParticleArrays& p, const std::vector<ContactRecord>& contacts,
                              const SceneConfig& config) {
  return SnapshotView{p.pos,    p.vel,    p.radius,
                      p.mass,   p.immobile, p.id,
                      contacts, config.cylinderRadius, config.contact.mu,
                      config.contact.mu_wall, config.floorZ};
}

void validate(const SnapshotView& s) {
  const size_t n = s.pos.size();
  auto sameSize = [n](const char* name, size_t m) {
    if (m != n)
      throw std::invalid_argument(std::string("SnapshotView.") + name + " has " +
                                  std::to_string(m) + " entries, pos has " + std::to_string(n));
  };
  sameSize("vel", s.vel.size());
  sameSize("radius", s.radius.size());
  sameSize("mass", s.mass.size());
  sameSize("immobile", s.immobile.size());
  sameSize("id", s.id.size());
  requirePositive("SnapshotView.cylinderRadius", s.cylinderRadius);
  requireFinite("SnapshotView.floorZ", s.floorZ);
  for (size_t c = 0; c < s.contacts.size(); ++c) {
    const ContactRecord& r = s.contacts[c];
    bool badI = r.i < 0 || static_cast<size_t>(r.i) >= n;
    bool badJ = r.kind == ContactKind::Pair && (r.j < 0 || static_cast<size_t>(r.j) >= n);
    if (badI || badJ)
      throw std::invalid_argument("SnapshotView.contacts[" + std::to_string(c) + "] refers to " +
                                  "particle " + std::to_string(badI ? r.i : r.j) + " of " +
                                  std::to_string(n));
  }
}

// ---- geometry of the pile ---------------------------------------------------------------

double baseTop(const SnapshotView& s) {
  validate(s);
  double top = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < s.pos.size(); ++i)
    if (s.immobile[i]) top = std::max(top, s.pos[i].z + s.radius[i]);
  return std::isfinite(top) ? top : s.floorZ;
}

Height pileHeight(const SnapshotView& s, const HeightOptions& options) {
  validate(s);
  if (!(options.topFraction >= 0 && options.topFraction <= 1))
    badOption("HeightOptions.topFraction", options.topFraction, "[0, 1]");
  if (options.minCount < 1) badOption("HeightOptions.minCount", options.minCount, ">= 1");
  std::vector<size_t> mobile;
  for (size_t i = 0; i < s.pos.size(); ++i)
    if (!s.immobile[i]) mobile.push_back(i);
  Height h;
  const size_t n = mobile.size();
  size_t k = std::max<size_t>(options.minCount,
                              static_cast<size_t>(std::ceil(options.topFraction * n)));
  k = std::min(k, n);
  h.count = static_cast<int>(k);
  std::ostringstream def;
  def << "mean of z + radius over the " << k << " mobile particles with the highest centres (top "
      << options.topFraction * 100 << "% of " << n << ", at least " << options.minCount << ")";
  h.definition = def.str();
  if (k == 0) return h;
  std::nth_element(mobile.begin(), mobile.begin() + (k - 1), mobile.end(),
                   [&](size_t a, size_t b) { return s.pos[a].z > s.pos[b].z; });
  double sum = 0;
  for (size_t m = 0; m < k; ++m) sum += s.pos[mobile[m]].z + s.radius[mobile[m]];
  h.z0 = sum / k;
  return h;
}

// ---- packing fraction -------------------------------------------------------------------

double sphereVolumeInRegion(Vec3 c, double a, const Region& region) {
  if (!(a > 0)) return 0;
  const double t1 = std::max(-a, region.zMin - c.z);
  const double t2 = std::min(a, region.zMax - c.z);
  if (!(t2 > t1) || !(region.rMax > 0)) return 0;
  const double rho = radialDistance(c);
  if (rho - a >= region.rMax) return 0;
  if (rho + a <= region.rMax) {
    // Entirely inside radially: the slab of a sphere between two planes, exactly.
    auto prim = [a](double t) { return kPi * (a * a * t - t * t * t / 3); };
    return prim(t2) - prim(t1);
  }
  // Cut by the curved side: integrate the disk-intersection area over z. With
  // t = a sin(theta) the slice radius s = a cos(theta) is smooth at the poles; the integrand
  // has kinks where the slice circle touches the cylinder, so the interval is split there.
  std::vector<double> cuts = {std::asin(t1 / a), std::asin(t2 / a)};
  for (double b : {std::abs(region.rMax - rho), region.rMax + rho}) {
    if (b >= a) continue;
    double th = std::acos(b / a);  // s = b at theta = +-th
    for (double c2 : {-th, th})
      if (c2 > cuts[0] && c2 < cuts[1]) cuts.push_back(c2);
  }
  std::sort(cuts.begin(), cuts.end());
  const GaussLegendre& gl = gaussLegendre();
  double volume = 0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    double lo = cuts[k], hi = cuts[k + 1];
    double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (int q = 0; q < GaussLegendre::kOrder; ++q) {
      double th = mid + half * gl.x[q];
      double s = a * std::cos(th);
      volume += gl.w[q] * half * diskIntersectionArea(s, rho, region.rMax) * s;  // dt = s dtheta
    }
  }
  return volume;
}

PackingFraction packingFraction(const SnapshotView& s, double baseTopZ, double z0,
                                const BulkRegionOptions& options) {
  validate(s);
  requireFinite("baseTop", baseTopZ);
  requireFinite("z0", z0);
  requireFinite("BulkRegionOptions.wallInset", options.wallInset);
  requireFinite("BulkRegionOptions.aboveBase", options.aboveBase);
  requireFinite("BulkRegionOptions.belowTop", options.belowTop);
  PackingFraction out;
  out.region = Region{s.cylinderRadius - options.wallInset, baseTopZ + options.aboveBase,
                      z0 - options.belowTop};
  out.method =
      "exact sphere volume inside the cylinder slab (caps at the planes, side cut integrated)";
  double massSum = 0, volumeSum = 0;
  for (size_t i = 0; i < s.pos.size(); ++i) {
    if (s.immobile[i]) continue;
    massSum += s.mass[i];
    volumeSum += 4.0 / 3.0 * kPi * s.radius[i] * s.radius[i] * s.radius[i];
  }
  if (volumeSum > 0) out.materialDensity = massSum / volumeSum;
  const Region& g = out.region;
  if (!(g.rMax > 0) || !(g.zMax > g.zMin)) return out;
  double inside = 0;
  for (size_t i = 0; i < s.pos.size(); ++i) {
    if (s.immobile[i]) continue;
    double v = sphereVolumeInRegion(s.pos[i], s.radius[i], g);
    if (v > 0) {
      inside += v;
      ++out.particles;
    }
  }
  out.phi = inside / (kPi * g.rMax * g.rMax * (g.zMax - g.zMin));
  out.density = out.phi * out.materialDensity;
  return out;
}

// ---- stress ------------------------------------------------------------------------------

StressProfile stressProfile(const SnapshotView& s, double zStart, double zEnd,
                            const StressProfileOptions& options) {
  validate(s);
  requirePositive("StressProfileOptions.slabThickness", options.slabThickness);
  requireFinite("zStart", zStart);
  requireFinite("zEnd", zEnd);
  if (!(zEnd > zStart)) badOption("zEnd", zEnd, "> zStart = " + num(zStart));
  const double h = options.slabThickness;
  const int64_t slabs = static_cast<int64_t>(std::floor((zEnd - zStart) / h)) + 1;
  StressProfile out;
  out.slabThickness = h;
  out.zStart = zStart;
  out.z.resize(slabs);
  out.sigmaZZ.assign(slabs, 0.0);
  out.sigmaRR.assign(slabs, 0.0);
  out.count.assign(slabs, 0);
  out.belowBaseTop.assign(slabs, 0);
  const double top = baseTop(s);
  for (int64_t k = 0; k < slabs; ++k) {
    out.z[k] = zStart + (k + 0.5) * h;
    out.belowBaseTop[k] = (zStart + k * h < top) ? 1 : 0;
  }
  // Slab of each particle, -1 outside the profile.
  std::vector<int64_t> slabOf(s.pos.size(), -1);
  for (size_t i = 0; i < s.pos.size(); ++i) {
    double k = std::floor((s.pos[i].z - zStart) / h);
    if (k >= 0 && k < static_cast<double>(slabs)) slabOf[i] = static_cast<int64_t>(k);
  }
  // Accumulate the virial sums (force x length), then divide by the slab volume.
  for (size_t i = 0; i < s.pos.size(); ++i) {
    int64_t k = slabOf[i];
    if (k < 0) continue;
    ++out.count[k];
    Vec3 v = s.vel[i];
    out.sigmaZZ[k] += s.mass[i] * v.z * v.z;
    out.sigmaRR[k] += s.mass[i] * radialProduct(v, v, s.pos[i]);
  }
  for (const ContactRecord& c : s.contacts) {
    const Vec3 b = c.branch, f = c.force;
    if (isWall(c.kind)) {
      int64_t k = slabOf[c.i];
      if (k < 0) continue;
      out.sigmaZZ[k] += b.z * f.z;
      out.sigmaRR[k] += radialProduct(b, f, s.pos[c.i]);
      continue;
    }
    // Pair listed once: half to each particle's slab; (-b)(-F) = bF for j.
    int64_t ki = slabOf[c.i], kj = slabOf[c.j];
    if (ki >= 0) {
      out.sigmaZZ[ki] += 0.5 * b.z * f.z;
      out.sigmaRR[ki] += 0.5 * radialProduct(b, f, s.pos[c.i]);
    }
    if (kj >= 0) {
      out.sigmaZZ[kj] += 0.5 * b.z * f.z;
      out.sigmaRR[kj] += 0.5 * radialProduct(b, f, s.pos[c.j]);
    }
  }
  const double volume = kPi * s.cylinderRadius * s.cylinderRadius * h;
  for (int64_t k = 0; k < slabs; ++k) {
    out.sigmaZZ[k] /= volume;
    out.sigmaRR[k] /= volume;
  }
  return out;
}

SaturationStress saturationStress(const StressProfile& p, double baseTopZ, double z0,
                                  const SaturationOptions& options) {
  requireFinite("baseTop", baseTopZ);
  requireFinite("z0", z0);
  requireFinite("SaturationOptions.aboveBase", options.aboveBase);
  if (!(options.fraction > 0 && options.fraction <= 1))
    badOption("SaturationOptions.fraction", options.fraction, "(0, 1]");
  if (p.z.size() != p.sigmaZZ.size() || p.z.size() != p.belowBaseTop.size())
    throw std::invalid_argument("StressProfile arrays z, sigmaZZ, belowBaseTop differ in length");
  SaturationStress out;
  out.zMin = baseTopZ + options.aboveBase;
  out.zMax = out.zMin + options.fraction * (z0 - out.zMin);
  out.depthMin = z0 - out.zMax;
  out.depthMax = z0 - out.zMin;
  std::vector<double> values;
  for (size_t k = 0; k < p.z.size(); ++k)
    if (!p.belowBaseTop[k] && p.z[k] >= out.zMin && p.z[k] <= out.zMax)
      values.push_back(p.sigmaZZ[k]);
  out.slabs = static_cast<int>(values.size());
  if (values.empty()) return out;
  out.ok = true;
  double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double var = 0;
  for (double v : values) var += (v - mean) * (v - mean);
  out.value = mean;
  out.stddev = values.size() > 1 ? std::sqrt(var / (values.size() - 1)) : 0.0;
  std::sort(values.begin(), values.end());
  size_t m = values.size() / 2;
  out.median = values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
  return out;
}

// ---- base load ---------------------------------------------------------------------------

double baseLoad(const SnapshotView& s) {
  validate(s);
  double load = 0;  // downward positive
  for (const ContactRecord& c : s.contacts) {
    bool mobileI = !s.immobile[c.i];
    switch (c.kind) {
      case ContactKind::Pair: {
        bool mobileJ = !s.immobile[c.j];
        // Force on the base particle, taken downward positive: -F_z on i, or +F_z when the
        // base particle is j (it feels -F).
        if (!mobileI && mobileJ) load -= c.force.z;
        if (mobileI && !mobileJ) load += c.force.z;
        break;
      }
      case ContactKind::Floor:
        if (mobileI) load += c.force.z;  // the floor feels -F
        break;
      case ContactKind::SideWall:
        break;
    }
  }
  return load;
}

double mobileMass(const SnapshotView& s) {
  validate(s);
  double m = 0;
  for (size_t i = 0; i < s.pos.size(); ++i)
    if (!s.immobile[i]) m += s.mass[i];
  return m;
}

double apparentMassFromLoad(double load, double mass, double g) {
  if (!(mass > 0) || !(g > 0)) return kNaN;
  return load / (mass * g);
}

ApparentMass apparentMass(const SnapshotView& s, double g) {
  ApparentMass out;
  out.baseLoad = baseLoad(s);
  out.mobileMass = mobileMass(s);
  out.value = apparentMassFromLoad(out.baseLoad, out.mobileMass, g);
  return out;
}

// ---- mobilisation of friction ------------------------------------------------------------

double contactZeta(const ContactRecord& c, double mu, double muWall) {
  double coefficient = isWall(c.kind) ? muWall : mu;
  if (!(c.fn > 0) || !(coefficient > 0)) return kNaN;
  return c.ft / (coefficient * c.fn);
}

int zetaBin(double zeta, int bins, double limitTolerance) {
  if (zeta >= 1 - limitTolerance) return bins;  // Coulomb bin, round-off above 1 included
  int k = static_cast<int>(std::floor(zeta * bins));
  return std::clamp(k, 0, bins - 1);
}

ZetaHistograms zetaHistograms(const SnapshotView& s, double baseTopZ, double z0,
                              const ZetaOptions& o) {
  validate(s);
  requireFinite("baseTop", baseTopZ);
  requireFinite("z0", z0);
  if (o.bins < 1) badOption("ZetaOptions.bins", o.bins, ">= 1");
  if (!(o.limitTolerance >= 0 && o.limitTolerance < 1.0 / o.bins))
    badOption("ZetaOptions.limitTolerance", o.limitTolerance, "[0, 1/bins)");
  requireFinite("ZetaOptions.coulombThreshold", o.coulombThreshold);
  if (!(o.wallLowFraction <= o.wallHighFraction))
    badOption("ZetaOptions.wallLowFraction", o.wallLowFraction,
              "<= wallHighFraction = " + num(o.wallHighFraction));
  ZetaHistograms out;
  out.binEdges.resize(o.bins + 2);
  for (int k = 0; k < o.bins + 2; ++k) out.binEdges[k] = static_cast<double>(k) / o.bins;
  out.bulk.assign(o.bins + 1, 0);
  out.wall.assign(o.bins + 1, 0);
  out.wallTop.assign(o.bins + 1, 0);
  ZetaRegions& g = out.regions;
  g.bulk = Region{s.cylinderRadius - o.bulkWallInset, baseTopZ + o.bulkAboveBase,
                  z0 - o.bulkBelowTop};
  const double height = z0 - baseTopZ;
  g.wallZMin = baseTopZ + o.wallLowFraction * height;
  g.wallZMax = baseTopZ + o.wallHighFraction * height;
  g.wallTopZMin = z0 - o.wallTopDepth;

  int64_t at[3] = {0, 0, 0}, total[3] = {0, 0, 0};
  std::vector<int64_t>* sets[3] = {&out.bulk, &out.wall, &out.wallTop};
  auto add = [&](int set, double zeta) {
    ++(*sets[set])[zetaBin(zeta, o.bins, o.limitTolerance)];
    ++total[set];
    if (zeta > o.coulombThreshold) ++at[set];
  };
  for (const ContactRecord& c : s.contacts) {
    double zeta = contactZeta(c, s.mu, s.muWall);
    if (std::isnan(zeta)) {
      ++out.undefined;
      continue;
    }
    if (c.kind == ContactKind::Pair) {
      Vec3 mid = s.pos[c.i] - 0.5 * c.branch;  // midpoint of the two centres
      if (radialDistance(mid) < g.bulk.rMax && mid.z >= g.bulk.zMin && mid.z < g.bulk.zMax)
        add(0, zeta);
    } else if (c.kind == ContactKind::SideWall) {
      double z = s.pos[c.i].z - c.branch.z;  // contact point
      if (z >= g.wallZMin && z < g.wallZMax) add(1, zeta);
      if (z >= g.wallTopZMin) add(2, zeta);
    }
  }
  auto fraction = [&](int set) { return total[set] ? double(at[set]) / total[set] : kNaN; };
  out.coulombBulk = fraction(0);
  out.coulombWall = fraction(1);
  out.coulombWallTop = fraction(2);
  return out;
}

// ---- displacement between two states -----------------------------------------------------

Displacements displacements(const SnapshotView& from, const SnapshotView& to, double z0From,
                            const DisplacementOptions& o) {
  validate(from);
  validate(to);
  requireFinite("z0From", z0From);
  requireFinite("DisplacementOptions.minHeightAboveFloor", o.minHeightAboveFloor);
  requireFinite("DisplacementOptions.topExclusion", o.topExclusion);
  requirePositive("DisplacementOptions.histogramBinWidth", o.histogramBinWidth);
  requirePositive("DisplacementOptions.mapRBin", o.mapRBin);
  requirePositive("DisplacementOptions.mapZBin", o.mapZBin);
  Displacements out;
  out.zMin = from.floorZ + o.minHeightAboveFloor;
  out.zMax = z0From - o.topExclusion;

  std::unordered_map<int64_t, size_t> index;
  index.reserve(to.id.size());
  for (size_t k = 0; k < to.id.size(); ++k) index.emplace(to.id[k], k);

  struct Sample {
    Vec3 p0;
    double dz, dzOverD;
  };
  std::vector<Sample> samples;
  for (size_t i = 0; i < from.pos.size(); ++i) {
    if (from.immobile[i]) continue;
    Vec3 p0 = from.pos[i];
    if (!(p0.z >= out.zMin && p0.z < out.zMax)) continue;
    auto it = index.find(from.id[i]);
    if (it == index.end()) {
      ++out.unmatched;
      continue;
    }
    double dz = to.pos[it->second].z - p0.z;
    samples.push_back({p0, dz, dz / (2 * from.radius[i])});
  }
  out.selected = static_cast<int64_t>(samples.size());

  // Map bins exist whatever the selection, so that an empty map still has its axes.
  const int nr = std::max(1, static_cast<int>(std::ceil(from.cylinderRadius / o.mapRBin)));
  const int nz = out.zMax > out.zMin
                     ? std::max(1, static_cast<int>(std::ceil((out.zMax - out.zMin) / o.mapZBin)))
                     : 0;
  for (int k = 0; k <= nr; ++k) out.rEdges.push_back(k * o.mapRBin);
  if (nz > 0)
    for (int k = 0; k <= nz; ++k) out.zEdges.push_back(out.zMin + k * o.mapZBin);
  std::vector<std::vector<double>> sum(nz, std::vector<double>(nr, 0.0));
  out.mapCounts.assign(nz, std::vector<int64_t>(nr, 0));
  for (const Sample& sm : samples) {
    int ir = std::clamp(static_cast<int>(std::floor(radialDistance(sm.p0) / o.mapRBin)), 0, nr - 1);
    int iz = std::clamp(static_cast<int>(std::floor((sm.p0.z - out.zMin) / o.mapZBin)), 0, nz - 1);
    sum[iz][ir] += sm.dz;
    ++out.mapCounts[iz][ir];
  }
  out.meanDz.assign(nz, std::vector<double>(nr, kNaN));
  for (int iz = 0; iz < nz; ++iz)
    for (int ir = 0; ir < nr; ++ir)
      if (out.mapCounts[iz][ir] > 0) out.meanDz[iz][ir] = sum[iz][ir] / out.mapCounts[iz][ir];

  if (samples.empty()) return out;
  // Histogram edges on multiples of the bin width, covering all samples.
  const double w = o.histogramBinWidth;
  double lo = samples[0].dzOverD, hi = lo;
  for (const Sample& sm : samples) {
    lo = std::min(lo, sm.dzOverD);
    hi = std::max(hi, sm.dzOverD);
  }
  const double first = std::floor(lo / w);
  const int bins = static_cast<int>(std::floor(hi / w) - first) + 1;
  for (int k = 0; k <= bins; ++k) out.histogramEdges.push_back((first + k) * w);
  out.histogramCounts.assign(bins, 0);
  for (const Sample& sm : samples) {
    int k = static_cast<int>(std::floor(sm.dzOverD / w) - first);
    ++out.histogramCounts[std::clamp(k, 0, bins - 1)];
  }
  return out;
}

}  // namespace silodem::studies
