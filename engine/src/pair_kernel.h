#pragma once
// The pair-force stage of one block (force_blocks.h): every near pair (near_list.h) of the
// block's grains once, Newton's third law inside the block, the cross buffer for partners in
// later blocks; and the near build of a block.
// A function of plain locals: through the step's references every store to a force could
// alias a constant (both are doubles), and the compiler would reload them all per contact.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "contact_law.h"
#include "grain_properties.h"
#include "hot_grains.h"
#include "near_list.h"
#include "near_skin.h"
#include "silodem/engine/vec3.h"

namespace silodem {

// Entries a chunk of the lane passes: their arrays (24 of them) stay in the L1 cache.
inline constexpr int kLaneChunk = 128;

// A lane's force, formed as one pass forms it (for the pair and side-wall kernels' lanes, whose
// `Lanes` both have these fields). With friction the Coulomb branch lies between the normal
// force's product and its sum with the tangential force, so one pass rounds the product first;
// in lanes the compiler would fuse the two, so the parts are added here. Without friction one
// pass fuses the product into the force sums that use it; formed here, inlined next to those
// sums, it is fused the same way.
template <bool Friction, class Lanes>
inline Vec3 laneForce(const Lanes& ln, int q) {
  if constexpr (Friction) return Vec3{ln.nx[q], ln.ny[q], ln.nz[q]} + Vec3{ln.fx[q], ln.fy[q], ln.fz[q]};
  else return ln.fn[q] * Vec3{ln.ux[q], ln.uy[q], ln.uz[q]};
}

// a + s v with one rounding where the processor fuses multiply and add (the compiler then
// contracts such sums too), else with two, as the compiler would compute it.
inline Vec3 fusedMultiplyAdd(double s, Vec3 v, Vec3 a) {
#ifdef __FP_FAST_FMA
  return {std::fma(s, v.x, a.x), std::fma(s, v.y, a.y), std::fma(s, v.z, a.z)};
#else
  return a + s * v;
#endif
}

// v where the mask is all ones, +0 where it is zero: exact, and without a branch.
inline Vec3 maskedVec(Vec3 v, uint64_t mask) {
  auto m = [mask](double x) {
    uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    b &= mask;
    std::memcpy(&x, &b, sizeof b);
    return x;
  };
  return {m(v.x), m(v.y), m(v.z)};
}

struct PairKernelData {
  const int32_t* off;
  const int32_t* partner;
  Vec3* shear;
  const int32_t* crossBegin;
  const int32_t* crossSlot;
  Vec3* crossF;
  Vec3* crossT;
  const Vec3* pos;
  const Vec3* vel;
  const Vec3* omega;
  Vec3* force;
  Vec3* torque;
  NearEntry* near;
  Vec3* nearSpring;  // with friction: the near entries' springs (near_list.h)
  int32_t* nearEnd;
  Vec3* nearBuiltAt;
  const uint8_t* hot;  // per grain: all its list pairs are near entries (hot_grains.h)
  Vec3* hotAt;
  int laneChunk;  // entries a chunk of the lane passes, 1 to kLaneChunk
  GrainProperties grains;
  Vec3 g;
  double mu;
  LawConstants lc;
};

// With friction, writes the springs of the block's near entries back to the list's.
template <bool PF>
inline void writeBackNearSprings(const PairKernelData& kd, int b0, int b1) {
  if constexpr (PF) {
    if (b0 >= b1) return;
    const NearEntry* __restrict near = kd.near;
    const Vec3* __restrict spring = kd.nearSpring;
    Vec3* __restrict shear = kd.shear;
    for (int q = kd.off[b0], qEnd = kd.nearEnd[b1 - 1]; q < qEnd; ++q) shear[near[q].entry] = spring[q];
  }
}

// Builds the near entries (near_list.h) of the block's grains from the current positions, at
// this second skin, and clears the springs and cross slots of the entries left out, as the step
// would. Every pair of a hot grain is kept (hot_grains.h). The springs are taken from the
// list's: write the old near entries' back first. Adds to `counts` the block's list entries and
// those within half, one and two skins.
template <bool PF, bool U>
inline void buildNearEntries(const PairKernelData& kd, int b0, int b1, double skin,
                             NearSkinChooser::Counts& counts) {
  const int32_t* __restrict off = kd.off;
  const int32_t* __restrict partner = kd.partner;
  Vec3* __restrict shear = kd.shear;
  const Vec3* __restrict pos = kd.pos;
  NearEntry* __restrict near = kd.near;
  Vec3* __restrict nearSpring = kd.nearSpring;
  const uint8_t* __restrict hot = kd.hot;
  const GrainProperties gp = kd.grains;
  int q = b0 < b1 ? off[b0] : 0;
  // The counts by distance alone, the hot grains' extra entries left out, so that the three
  // widths are compared on the same terms (near_skin.h).
  int64_t half = 0, same = 0, twice = 0;
  for (int i = b0; i < b1; ++i) {
    const Vec3 ri = pos[i];
    const double ai = gp.radiusOf<U>(i);
    const bool hotI = hot[i];
    const int split = kd.crossBegin[i], eEnd = off[i + 1];
    Vec3* __restrict cf = kd.crossF + (kd.crossSlot[i] - split);
    Vec3* __restrict ct = PF ? kd.crossT + (kd.crossSlot[i] - split) : nullptr;
    auto keep = [&](int e) {
      const int j = partner[e];
      const double rs = ai + gp.radiusOf<U>(j);
      const double d2 = norm2(ri - pos[j]);
      const double cutHalf = rs + 0.5 * skin, cutTwice = rs + 2 * skin;
      half += d2 < cutHalf * cutHalf;
      twice += d2 < cutTwice * cutTwice;
      const double cut = rs + skin;
      const bool within = d2 < cut * cut;
      same += within;
      // Without a branch: about half the list's entries are kept, in no order the processor
      // could guess. The entry and its spring are written at the next slot either way (it lies
      // at or before this entry's, in the block's own range), and the slot is taken if kept.
      // (Clearing a left-out spring only where it held a bit, behind a branch, made the build
      // slower than before: 121 us a step against 109 at 101,182 grains.)
      const bool kept = within | hotI | (hot[j] != 0);
      if constexpr (PF) {
        const Vec3 sh = shear[e];
        nearSpring[q] = sh;
        shear[e] = maskedVec(sh, kept ? ~uint64_t{0} : 0);
      }
      near[q] = {e, i, j};
      q += kept;
      return kept;
    };
    for (int e = off[i]; e < split; ++e) keep(e);
    for (int e = split; e < eEnd; ++e) {
      if (keep(e)) continue;
      cf[e] = {};
      if constexpr (PF) ct[e] = {};
    }
    kd.nearEnd[i] = q;
    kd.nearBuiltAt[i] = hotI ? HotGrains::notChecked() : ri;
    if (hotI) kd.hotAt[i] = ri;
  }
  if (b0 < b1) {
    counts.half += half;
    counts.same += same;
    counts.twice += twice;
    counts.listEntries += off[b1] - off[b0];
  }
}

// A cross slot of a grain on another thread, written past the cache (a non-temporal store):
// the other core reads it from memory after the writer's flag, and the writer does not wait
// for that core's copy of the line, which it read at its last gather. With the cores of the
// 2-core VM far apart (a round trip of about 400 ns between them), the first thread's last
// block took 2 to 3 us a step less, and two threads at 3,077 grains ran at 1.80x one thread
// against 1.76x (medians of 10 alternated rounds). The caller fences the stores before it
// raises its flag (finishCrossStores). `pastCache` false: a plain store.
inline void storeCrossSlot(Vec3* slot, const Vec3& v, bool pastCache) {
#if defined(__x86_64__)
  if (pastCache) {
    long long q[3];
    std::memcpy(q, &v, sizeof q);
    long long* to = reinterpret_cast<long long*>(slot);
    _mm_stream_si64(to, q[0]);
    _mm_stream_si64(to + 1, q[1]);
    _mm_stream_si64(to + 2, q[2]);
    return;
  }
#endif
  *slot = v;
}

// The cross slots written by storeCrossSlot are visible, to a thread that sees a flag raised
// after this, before the flag.
inline void finishCrossStores() {
#if defined(__x86_64__)
  _mm_sfence();
#endif
}

// PF: pair friction; Rot: torques kept; U: grain properties are the constants. `toOtherThread`:
// the block's cross slots belong to another thread's grains (storeCrossSlot).
// The block's near entries go in chunks of kLaneChunk (fewer at the block's end, or when
// EngineAids::laneChunk says so), each in three passes:
//   A. gather, entry by entry: the separation, the relative velocity, the spring;
//   B. the contact law over the chunk's entries, each independent of the others, so the
//      processor overlaps them (and the compiler may run them in vector lanes);
//   C. the forces added up, entry by entry in the order of the list, with no branch where a
//      grain's entries end: each grain's own sum goes to `ownF`/`ownT` (scratch of the
//      block's size, zero between blocks), added to its force when the block is done.
// Every quantity is computed by the same operations as in one pass, and every sum keeps its
// terms and their order: the bits are those of a single pass over the entries.
template <NormalLaw L, bool PF, bool Rot, bool U>
inline void pairForces(const PairKernelData& kd, int b0, int b1, Vec3* __restrict ownF, Vec3* __restrict ownT,
                       bool toOtherThread) {
  constexpr int kBatch = kLaneChunk;
  const int chunk = kd.laneChunk;
  const int32_t* __restrict off = kd.off;
  Vec3* __restrict spring = kd.nearSpring;
  const int32_t* __restrict crossBegin = kd.crossBegin;
  const int32_t* __restrict crossSlot = kd.crossSlot;
  Vec3* __restrict crossF = kd.crossF;
  Vec3* __restrict crossT = kd.crossT;
  const Vec3* __restrict pos = kd.pos;
  const Vec3* __restrict vel = kd.vel;
  const Vec3* __restrict omega = kd.omega;
  Vec3* __restrict force = kd.force;
  Vec3* __restrict torque = kd.torque;
  const NearEntry* __restrict near = kd.near;
  const int32_t* __restrict nearEnd = kd.nearEnd;
  const GrainProperties gp = kd.grains;
  const int nMob = gp.nMobile;
  const Vec3 g = kd.g;
  const double mu = kd.mu;
  const LawConstants lc = kd.lc;
  // Combined by the operations of the per-grain path: both paths give the same bits.
  const double rsU = gp.uRadius + gp.uRadius;
  const double meffMobile = 1.0 / (gp.uInvMass + gp.uInvMass), meffBase = 1.0 / (gp.uInvMass + 0.0);
  for (int k = b0; k < b1; ++k) {
    force[k] = k < nMob ? gp.massOf<U>(k) * g : Vec3{};
    if constexpr (Rot) torque[k] = {};
  }
  // The chunk's entries, one lane each (structure of arrays, so pass B can run in lanes); one
  // object, so that every field is at a fixed offset from the stack pointer.
  struct Lanes {
    alignas(64) double dx[kBatch], dy[kBatch], dz[kBatch], r2[kBatch], rs[kBatch], meff[kBatch];
    alignas(64) double vx[kBatch], vy[kBatch], vz[kBatch];  // vi - vj
    alignas(64) double wx[kBatch], wy[kBatch], wz[kBatch];  // ai wi + aj wj
    alignas(64) double sx[kBatch], sy[kBatch], sz[kBatch];  // the spring, then its update
    alignas(64) double nx[kBatch], ny[kBatch], nz[kBatch];  // the normal force
    alignas(64) double fx[kBatch], fy[kBatch], fz[kBatch];  // the tangential force
    alignas(64) double tx[kBatch], ty[kBatch], tz[kBatch];  // n x F_t
    alignas(64) double fn[kBatch], ux[kBatch], uy[kBatch], uz[kBatch];  // no friction: F_n, n
    bool touch[kBatch];
  } ln;
  // The block's near entries are [off[b0], qEnd); pass A goes on at qa; pass C at near slot
  // tc, with the sums of grain `owner` so far.
  const int qBegin = b0 < b1 ? off[b0] : 0, qEnd = b0 < b1 ? nearEnd[b1 - 1] : 0;
  int qa = qBegin, tc = qBegin, owner = -1;
  Vec3 Fi{}, Ti{};
  while (qa < qEnd) {
    // A. Gather the chunk's near entries.
    const int n = std::min(chunk, qEnd - qa);
    for (int l = 0; l < n; ++l) {
      // One entry at a time (the empty statement keeps the compiler from it): in lanes, the
      // scattered loads would be gathers, which cost more here.
      asm volatile("");
      const NearEntry ne = near[qa + l];
      const int i = ne.owner, j = ne.partner;
      const Vec3 d = pos[i] - pos[j];
      const double r2 = norm2(d);
      const double ai = gp.radiusOf<U>(i), aj = gp.radiusOf<U>(j);
      const double rs = U ? rsU : ai + aj;
      ln.dx[l] = d.x; ln.dy[l] = d.y; ln.dz[l] = d.z;
      ln.r2[l] = r2;
      ln.rs[l] = rs;
      ln.touch[l] = !(r2 >= rs * rs);  // a NaN distance counts as touching, as before
      const Vec3 v = vel[i] - vel[j];
      ln.vx[l] = v.x; ln.vy[l] = v.y; ln.vz[l] = v.z;
      if constexpr (PF) {
        const Vec3 w = ai * omega[i] + aj * omega[j];
        ln.wx[l] = w.x; ln.wy[l] = w.y; ln.wz[l] = w.z;
        const Vec3 sh = spring[qa + l];
        ln.sx[l] = sh.x; ln.sy[l] = sh.y; ln.sz[l] = sh.z;
      }
      double meff;
      if constexpr (U) meff = j < nMob ? meffMobile : meffBase;
      else meff = 1.0 / (gp.invMassOf<U>(i) + gp.invMass[j]);
      ln.meff[l] = meff;
    }
    qa += n;
    // B. The contact law, lane by lane (a lane that does not touch is computed and dropped).
    for (int l = 0; l < n; ++l) {
      const Vec3 d{ln.dx[l], ln.dy[l], ln.dz[l]};
      const double r = std::sqrt(ln.r2[l]);
      const Vec3 nrm = r > 0 ? (1.0 / r) * d : Vec3{0, 0, 1};
      Vec3 vrel{ln.vx[l], ln.vy[l], ln.vz[l]};
      // The rotational part of the surface velocity is tangential: only friction sees it.
      if constexpr (PF) vrel -= cross(Vec3{ln.wx[l], ln.wy[l], ln.wz[l]}, nrm);
      Vec3 sh{};
      if constexpr (PF) sh = {ln.sx[l], ln.sy[l], ln.sz[l]};
      const ContactResult c = contactForce<L, PF, true>(ln.rs[l] - r, nrm, vrel, ln.meff[l], mu, lc, sh);
      // The force in parts, put together in pass C as one pass rounds it (laneForce).
      if constexpr (PF) {
        ln.nx[l] = c.normal.x; ln.ny[l] = c.normal.y; ln.nz[l] = c.normal.z;
        ln.fx[l] = c.tangential.x; ln.fy[l] = c.tangential.y; ln.fz[l] = c.tangential.z;
      } else {
        ln.fn[l] = c.fnSigned;
        ln.ux[l] = nrm.x; ln.uy[l] = nrm.y; ln.uz[l] = nrm.z;
      }
      if constexpr (PF) {
        ln.tx[l] = c.nxFt.x; ln.ty[l] = c.nxFt.y; ln.tz[l] = c.nxFt.z;
        ln.sx[l] = sh.x; ln.sy[l] = sh.y; ln.sz[l] = sh.z;
      }
    }
    // C. The sums, in the list's order, entry by entry. A grain's own sum runs from its first
    // entry on and is stored after each (the last store is the whole sum); it is added to the
    // grain's force once the block is done, which gives the bits of adding it at the grain's
    // last entry: only grains of lower index have this grain as partner (a half list), and
    // their entries come first.
    for (int q = 0; q < n; ++q, ++tc) {
      const NearEntry ne = near[tc];
      const int i = ne.owner, j = ne.partner;
      // Without a branch: where a grain's entries end depends on the packing, and at a branch
      // the processor would miss about once a grain.
      const uint64_t keep = i == owner ? ~uint64_t{0} : 0;
      owner = i;
      Fi = maskedVec(Fi, keep);
      if constexpr (PF) Ti = maskedVec(Ti, keep);
      if (!ln.touch[q]) {
        if constexpr (PF) spring[tc] = {};
        if (j >= b1) {
          const int slot = crossSlot[i] - crossBegin[i] + ne.entry;
          storeCrossSlot(crossF + slot, Vec3{}, toOtherThread);
          if constexpr (PF) storeCrossSlot(crossT + slot, Vec3{}, toOtherThread);
        }
        continue;
      }
      // The parts every touching pair has, then the partner's side: the grain in this block,
      // or the cross slot of a grain in a later one.
      Vec3 nxFt{};
      if constexpr (PF) {
        nxFt = {ln.tx[q], ln.ty[q], ln.tz[q]};
        spring[tc] = {ln.sx[q], ln.sy[q], ln.sz[q]};
        Ti -= gp.radiusOf<U>(i) * nxFt;
        ownT[i - b0] = Ti;
      }
      if (j < b1) {
        if constexpr (PF) {
          const Vec3 f = laneForce<PF>(ln, q);
          Fi += f;
          force[j] -= f;
          torque[j] -= gp.radiusOf<U>(j) * nxFt;
        } else {
          // Without friction one pass fused the normal force's product into both sums here
          // (its only uses); said outright, so that the compiler cannot share one rounded
          // product with the branch below, whose store needs it rounded.
          const double fn = ln.fn[q];
          const Vec3 u{ln.ux[q], ln.uy[q], ln.uz[q]};
          Fi = fusedMultiplyAdd(fn, u, Fi);
          force[j] = fusedMultiplyAdd(-fn, u, force[j]);
        }
      } else {
        const int slot = crossSlot[i] - crossBegin[i] + ne.entry;
        const Vec3 f = laneForce<PF>(ln, q);
        Fi += f;
        storeCrossSlot(crossF + slot, f, toOtherThread);
        if constexpr (PF) storeCrossSlot(crossT + slot, nxFt, toOtherThread);
      }
      ownF[i - b0] = Fi;
    }
  }
  // The grains' own sums (zero for a grain without touching entries, as a sum of no terms),
  // and the scratch cleared for the next block.
  for (int i = b0; i < b1; ++i) {
    force[i] += ownF[i - b0];
    ownF[i - b0] = {};
    if constexpr (Rot) {
      torque[i] += ownT[i - b0];
      ownT[i - b0] = {};
    }
  }
}

}  // namespace silodem
