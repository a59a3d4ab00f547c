#pragma once
// Measurements on one state of a packing (docs/physics.md, "Measurements"): height, bulk packing
// fraction, virial stress in slabs, saturation stress, apparent mass, zeta histograms, and
// displacements between two states. Plain functions on a read-only view; every result carries
// the bounds it used so that the JSON can say where each number comes from.
// Reduced units: lengths in d, stresses in mg/d^2, forces in mg.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "silodem/engine/simulation.h"

namespace silodem::studies {

// One state as the measurements see it. All particle arrays have one entry per particle, in
// the engine's order; contact indices i, j refer to that order. Holds references only.
struct SnapshotView {
  const std::vector<Vec3>& pos;
  const std::vector<Vec3>& vel;
  const std::vector<double>& radius;
  const std::vector<double>& mass;
  const std::vector<uint8_t>& immobile;  // 1: base particle
  const std::vector<int64_t>& id;
  const std::vector<ContactRecord>& contacts;
  double cylinderRadius;  // R, d
  double mu;              // particle-particle friction
  double muWall;          // particle-wall friction (side wall and floor)
  double floorZ;          // flat floor under the base, d
};

// The view of an engine state. The arguments must outlive the view.
SnapshotView makeSnapshotView(const ParticleArrays& particles,
                              const std::vector<ContactRecord>& contacts,
                              const SceneConfig& config);

// Throws std::invalid_argument naming the array whose size or the contact whose index is wrong.
void validate(const SnapshotView& s);

// A cylinder r < rMax about the z axis between two horizontal planes, zMin <= z < zMax.
struct Region {
  double rMax = 0;
  double zMin = 0;
  double zMax = 0;
};

// ---- geometry of the pile ---------------------------------------------------------------

// Top of the rough base: the highest point z + radius of any immobile sphere; floorZ when
// there is none.
double baseTop(const SnapshotView& s);

struct HeightOptions {
  double topFraction = 0.01;  // share of the mobile particles averaged
  int minCount = 10;          // at least this many (all of them if fewer exist)
};
struct Height {
  double z0 = std::numeric_limits<double>::quiet_NaN();  // d
  int count = 0;                                         // particles averaged
  std::string definition;                                // goes to JSON height_definition
};
// z0 = mean of (z + radius) over the k mobile particles with the highest centres,
// k = max(minCount, ceil(topFraction * N_mobile)): the mean top of the surface grains, which
// is robust against a single grain perched on top.
Height pileHeight(const SnapshotView& s, const HeightOptions& options = {});

// ---- packing fraction -------------------------------------------------------------------

struct BulkRegionOptions {
  double wallInset = 1;  // rMax = R - wallInset, d (skips the wall layering)
  double aboveBase = 2;  // zMin = baseTop + aboveBase, d
  double belowTop = 3;   // zMax = z0 - belowTop, d
};
struct PackingFraction {
  double phi = std::numeric_limits<double>::quiet_NaN();      // 1; NaN if the region is empty
  double density = std::numeric_limits<double>::quiet_NaN();  // rho = phi * materialDensity, m/d^3
  double materialDensity = std::numeric_limits<double>::quiet_NaN();  // sum m / sum sphere volume
  Region region;
  int64_t particles = 0;  // mobile spheres that overlap the region
  std::string method;     // for the JSON
};
// phi = (volume of the mobile spheres inside the region) / (region volume), where each sphere
// counts with the exact part of its volume inside the cylinder slab (spherical caps at the
// planes; the cut by the curved side integrated by Gauss-Legendre quadrature over z, good to
// about 1e-9 of a sphere's volume).
// rho = phi * (sum m / sum 4/3 pi a^3) over mobile particles: = phi * m / (pi d^3 / 6).
PackingFraction packingFraction(const SnapshotView& s, double baseTop, double z0,
                                const BulkRegionOptions& options = {});

// Volume of the part of a sphere inside the cylinder r < rMax, zMin <= z <= zMax.
double sphereVolumeInRegion(Vec3 centre, double radius, const Region& region);

// ---- stress ------------------------------------------------------------------------------

struct StressProfileOptions {
  double slabThickness = 1;  // h, d
};
struct StressProfile {
  std::vector<double> z;        // slab centres, d
  std::vector<double> sigmaZZ;  // mg/d^2, compressive positive
  std::vector<double> sigmaRR;  // mg/d^2, compressive positive
  std::vector<int64_t> count;   // particles with centres in the slab
  std::vector<uint8_t> belowBaseTop;  // 1: the slab reaches below baseTop (not bulk)
  double slabThickness = 0;     // d
  double zStart = 0;            // bottom of the first slab, d
  std::string method = "virial-slab";
};
// Slabs [zStart + k h, zStart + (k+1) h) of the full cross-section, V = pi R^2 h, from zStart
// until the slab that contains zEnd (usually zStart = baseTop, zEnd = z0). For the particles
// whose centres lie in a slab (mobile and immobile alike; immobile ones have v = 0):
//   sigma_zz V = sum m v_z^2 + 1/2 sum over contacts of i: (r_ij)_z (F_ij)_z
// with r_ij = r_i - r_j and F_ij the force on i. For a repulsive contact r_ij . F_ij > 0, so
// the formula is compressive positive as it stands. A pair record (listed once) adds
// 1/2 b_z F_z to the slab of i and, since r_ji F_ji = (-b)(-F), the same to the slab of j.
// A wall or floor contact adds the full b F (b from the contact point to the centre): the
// wall has no slab to take the other half, and b is then the centre-to-contact lever arm that
// 1/2 r_ij is for a pair of equal spheres (Love-Weber form). Side-wall contacts thus add to
// sigma_rr (b horizontal) but not to sigma_zz.
// sigma_rr uses the radial unit vector e_r = (x, y, 0)/r at each particle's own centre:
//   sigma_rr V = sum m (v.e_r)^2 + 1/2 sum (b.e_r)(F.e_r) [+ full b F for walls];
// a particle on the axis (r < 1e-9 d) has no e_r and takes the mean of the xx and yy terms.
StressProfile stressProfile(const SnapshotView& s, double zStart, double zEnd,
                            const StressProfileOptions& options = {});

struct SaturationOptions {
  double aboveBase = 2;         // deep region starts at baseTop + aboveBase, d
  double fraction = 1.0 / 3.0;  // and spans this share of the rest of the pile height
};
struct SaturationStress {
  bool ok = false;  // false: no slab centre in the deep region
  double value = std::numeric_limits<double>::quiet_NaN();   // mean sigma_zz of the slabs, mg/d^2
  double median = std::numeric_limits<double>::quiet_NaN();  // mg/d^2
  double stddev = std::numeric_limits<double>::quiet_NaN();  // spread over the slabs, mg/d^2
  double zMin = 0, zMax = 0;          // slab centres used lie in [zMin, zMax], d
  double depthMin = 0, depthMax = 0;  // the same as depth z0 - z, d
  int slabs = 0;
};
// The depth-independent deep value: mean sigma_zz over the slabs whose centres lie in
// [baseTop + aboveBase, baseTop + aboveBase + fraction (z0 - baseTop - aboveBase)], i.e. the
// deepest `fraction` of the pile above the base region. Slabs flagged belowBaseTop are skipped.
SaturationStress saturationStress(const StressProfile& profile, double baseTop, double z0,
                                  const SaturationOptions& options = {});

// ---- base load ---------------------------------------------------------------------------

struct ApparentMass {
  double baseLoad = 0;    // mg, downward positive
  double mobileMass = 0;  // m
  double value = std::numeric_limits<double>::quiet_NaN();  // baseLoad / (mobileMass g), 1
};
// Base load from the contacts: the downward force that mobile particles exert on immobile
// particles and on the floor (contacts among immobile particles, or of an immobile particle
// with the floor, carry the base's own weight and are left out).
double baseLoad(const SnapshotView& s);
double mobileMass(const SnapshotView& s);
ApparentMass apparentMass(const SnapshotView& s, double g = 1);
// The same from a load measured elsewhere (e.g. Observables::baseLoad).
double apparentMassFromLoad(double baseLoad, double mobileMass, double g = 1);

// ---- mobilisation of friction ------------------------------------------------------------

struct ZetaOptions {
  int bins = 20;                  // bins of width 1/bins on [0, 1), plus one Coulomb bin
  double limitTolerance = 1e-9;   // zeta >= 1 - this lands in the Coulomb bin [1, 1 + 1/bins)
  double coulombThreshold = 0.99; // zeta above this counts as "at the Coulomb limit"
  double bulkWallInset = 2;       // bulk: contact midpoint at r < R - bulkWallInset
  double bulkAboveBase = 2;       //   and baseTop + bulkAboveBase <= z < z0 - bulkBelowTop
  double bulkBelowTop = 5;
  double wallLowFraction = 0.25;  // wall: side-wall contacts with baseTop + low H <= z
  double wallHighFraction = 0.75; //   < baseTop + high H, H = z0 - baseTop
  double wallTopDepth = 5;        // wall top: side-wall contacts with z >= z0 - wallTopDepth
};
struct ZetaRegions {
  Region bulk;                              // pair contacts, by midpoint of the two centres
  double wallZMin = 0, wallZMax = 0;        // side-wall contacts, by contact point z
  double wallTopZMin = 0;                   // side-wall contacts, z >= this
};
struct ZetaHistograms {
  std::vector<double> binEdges;             // bins + 2 edges: 0, 1/bins, ..., 1, 1 + 1/bins
  std::vector<int64_t> bulk, wall, wallTop; // counts per bin
  double coulombBulk = std::numeric_limits<double>::quiet_NaN();     // fraction, NaN if empty
  double coulombWall = std::numeric_limits<double>::quiet_NaN();
  double coulombWallTop = std::numeric_limits<double>::quiet_NaN();
  int64_t undefined = 0;  // contacts skipped because fn <= 0 or the friction coefficient is 0
  ZetaRegions regions;
};
// zeta = ft / (mu fn) for pair contacts, ft / (mu_w fn) for wall and floor contacts;
// NaN where fn <= 0 or the coefficient is 0.
double contactZeta(const ContactRecord& c, double mu, double muWall);
// Index of the zeta bin: floor(zeta * bins) for zeta < 1 - tolerance, else the Coulomb bin.
int zetaBin(double zeta, int bins, double limitTolerance);
ZetaHistograms zetaHistograms(const SnapshotView& s, double baseTop, double z0,
                              const ZetaOptions& options = {});

// ---- displacement between two states -----------------------------------------------------

struct DisplacementOptions {
  double minHeightAboveFloor = 10;  // select initial z >= floorZ + this, d
  double topExclusion = 10;         // and initial z < z0 - this, d
  double histogramBinWidth = 0.1;   // bins of dz/d, aligned on multiples of the width
  double mapRBin = 1;               // (r, z) map bin sizes, d; r from 0 to R
  double mapZBin = 2;
};
struct Displacements {
  double zMin = 0, zMax = 0;     // selection on the initial z, d
  int64_t selected = 0;          // mobile particles selected and found in the final state
  int64_t unmatched = 0;         // selected but absent from the final state (by id)
  std::vector<double> histogramEdges;   // of dz/d (d = 2 radius of the particle), 1
  std::vector<int64_t> histogramCounts;
  std::vector<double> rEdges, zEdges;   // map bins of the initial position, d
  std::vector<std::vector<double>> meanDz;      // [z row][r column], d; NaN where empty
  std::vector<std::vector<int64_t>> mapCounts;  // [z row][r column]
};
// dz = z(to) - z(from) of each mobile particle, matched by id, for the particles whose
// initial centre lies in [floorZ + minHeightAboveFloor, z0From - topExclusion).
Displacements displacements(const SnapshotView& from, const SnapshotView& to, double z0From,
                            const DisplacementOptions& options = {});

}  // namespace silodem::studies
