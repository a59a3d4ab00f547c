#pragma once
// The pair-force stage of one block (force_blocks.h): every near pair (near_list.h) of the
// block's grains once, Newton's third law inside the block, the cross buffer for partners in
// later blocks; and the near build of a block.
// A function of plain locals: through the step's references every store to a force could
// alias a constant (both are doubles), and the compiler would reload them all per contact.
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "contact_law.h"
#include "grain_properties.h"
#include "near_list.h"
#include "silodem/engine/vec3.h"

namespace silodem {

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
  int32_t* nearLocalEnd;
  int32_t* nearEnd;
  Vec3* nearBuiltAt;
  double nearSkin;
  GrainProperties grains;
  Vec3 g;
  double mu;
  LawConstants lc;
};

// Builds the near entries (near_list.h) of the block's grains from the current positions, and
// clears the springs and cross slots of the entries left out, as the step would.
template <bool PF, bool U>
inline void buildNearEntries(const PairKernelData& kd, int b0, int b1) {
  const int32_t* __restrict off = kd.off;
  const int32_t* __restrict partner = kd.partner;
  Vec3* __restrict shear = kd.shear;
  const Vec3* __restrict pos = kd.pos;
  NearEntry* __restrict near = kd.near;
  const GrainProperties gp = kd.grains;
  for (int i = b0; i < b1; ++i) {
    const Vec3 ri = pos[i];
    const double ai = gp.radiusOf<U>(i);
    const int split = kd.crossBegin[i], eEnd = off[i + 1];
    Vec3* __restrict cf = kd.crossF + (kd.crossSlot[i] - split);
    Vec3* __restrict ct = PF ? kd.crossT + (kd.crossSlot[i] - split) : nullptr;
    int q = off[i];
    auto keep = [&](int e) {
      const int j = partner[e];
      const double cut = ai + gp.radiusOf<U>(j) + kd.nearSkin;
      if (norm2(ri - pos[j]) < cut * cut) {
        near[q++] = {e, j};
        return true;
      }
      if constexpr (PF) shear[e] = {};
      return false;
    };
    for (int e = off[i]; e < split; ++e) keep(e);
    kd.nearLocalEnd[i] = q;
    for (int e = split; e < eEnd; ++e) {
      if (keep(e)) continue;
      cf[e] = {};
      if constexpr (PF) ct[e] = {};
    }
    kd.nearEnd[i] = q;
    kd.nearBuiltAt[i] = ri;
  }
}

// PF: pair friction; Rot: torques kept; U: grain properties are the constants.
template <NormalLaw L, bool PF, bool Rot, bool U>
inline void pairForces(const PairKernelData& kd, int b0, int b1) {
  const int32_t* __restrict off = kd.off;
  Vec3* __restrict shear = kd.shear;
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
  const int32_t* __restrict nearLocalEnd = kd.nearLocalEnd;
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
  for (int i = b0; i < b1; ++i) {
    const Vec3 ri = pos[i], vi = vel[i], wi = omega[i];
    const double ai = gp.radiusOf<U>(i);
    const double imi = gp.invMassOf<U>(i);
    Vec3 Fi{}, Ti{};
    const int split = crossBegin[i];
    Vec3* __restrict cf = crossF + (crossSlot[i] - split);
    Vec3* __restrict ct = PF ? crossT + (crossSlot[i] - split) : nullptr;
    // One entry; Local (a compile-time flag): the partner is in this block. Two loops, since
    // a block's entries come first in each run, so the loop body has no test for it.
    auto entry = [&](NearEntry ne, auto localTag) {
      constexpr bool Local = decltype(localTag)::value;
      const int e = ne.entry, j = ne.partner;
      const Vec3 d = ri - pos[j];
      const double r2 = norm2(d);
      const double aj = gp.radiusOf<U>(j);
      const double rs = U ? rsU : ai + aj;
      if (r2 >= rs * rs) {
        if constexpr (PF) shear[e] = {};
        if constexpr (!Local) {
          cf[e] = {};
          if constexpr (PF) ct[e] = {};
        }
        return;
      }
      const double r = std::sqrt(r2);
      const Vec3 nrm = r > 0 ? (1.0 / r) * d : Vec3{0, 0, 1};
      Vec3 vrel = vi - vel[j];
      // The rotational part of the surface velocity is tangential: only friction sees it.
      if constexpr (PF) vrel -= cross(ai * wi + aj * omega[j], nrm);
      double meff;
      if constexpr (U) meff = j < nMob ? meffMobile : meffBase;
      else meff = 1.0 / (imi + gp.invMass[j]);
      Vec3 dummy{};
      const ContactResult c =
          contactForce<L, PF, true>(rs - r, nrm, vrel, meff, mu, lc, PF ? shear[e] : dummy);
      Fi += c.force;
      if constexpr (PF) Ti -= ai * c.nxFt;
      if constexpr (Local) {
        force[j] -= c.force;
        if constexpr (PF) torque[j] -= aj * c.nxFt;
      } else {
        cf[e] = c.force;
        if constexpr (PF) ct[e] = c.nxFt;
      }
    };
    const int qLocal = nearLocalEnd[i], qEnd = nearEnd[i];
    for (int q = off[i]; q < qLocal; ++q) entry(near[q], std::true_type{});
    for (int q = qLocal; q < qEnd; ++q) entry(near[q], std::false_type{});
    force[i] += Fi;
    if constexpr (Rot) torque[i] += Ti;
  }
}

}  // namespace silodem
