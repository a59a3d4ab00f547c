#pragma once
// The side wall's forces on a block's wall candidates, in the three passes of the pair kernel
// (pair_kernel.h): gather, the contact law in lanes, then the sums grain by grain. The law and
// every operation are those of the scalar wall contact (Simulation::Impl::wallContacts), and
// the force is put together as it rounds it, so the bits are the same too; the floor, which
// few grains touch, stays scalar (the `floor` callable).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact_law.h"
#include "pair_kernel.h"
#include "silodem/engine/vec3.h"

namespace silodem {

// Whether a grain of radius a, at squared distance rho2 from the axis, touches the side wall.
inline bool touchesSideWall(double rho2, double a, double R) {
  const double lim = R - a;
  return lim <= 0 || rho2 > lim * lim;
}

// A side-wall contact's geometry, for the step's lanes and the scalar evaluation alike: the
// unit normal into the silo, the surface velocity relative to the wall, the overlap.
struct SideWallGeometry {
  Vec3 n, vrel;
  double rho, delta;
};
inline SideWallGeometry sideWallGeometry(double x, double y, double rho2, Vec3 v, Vec3 w, double a, double R,
                                         double vWall) {
  const double rho = std::sqrt(rho2);
  // A particle on the axis can only touch a wall narrower than itself; any normal will do.
  const Vec3 n = rho > 0 ? Vec3{-x / rho, -y / rho, 0} : Vec3{1, 0, 0};
  const Vec3 vrel = v - Vec3{0, 0, vWall} - a * cross(w, n);
  return {n, vrel, rho, rho + a - R};
}

struct SideWallKernelData {
  const int32_t* cand;
  const uint8_t* flags;  // per slot; `sideFlag` set: the side wall is a candidate
  const Vec3* pos;
  const Vec3* vel;
  const Vec3* omega;
  const double* radius;
  const double* mass;
  Vec3* force;
  Vec3* torque;
  Vec3* springs;  // per slot (with wall friction)
  double* fz;     // per slot: the side wall's vertical force of the step
  bool present;   // a side wall exists
  uint8_t sideFlag;
  double R, mu;
  int laneChunk;  // candidates a chunk, 1 to kLaneChunk (pair_kernel.h)
  LawConstants lc;
};

// WF: wall friction; Rot: torques kept. floor(i, flags, F, T) adds the floor's force.
template <NormalLaw L, bool WF, bool Rot, typename Floor>
inline void sideWallForces(const SideWallKernelData& kd, int c0, int c1, double vWall, Floor&& floor) {
  constexpr int kBatch = kLaneChunk;
  const int32_t* __restrict cand = kd.cand;
  const Vec3* __restrict pos = kd.pos;
  const Vec3* __restrict vel = kd.vel;
  const Vec3* __restrict omega = kd.omega;
  Vec3* __restrict force = kd.force;
  Vec3* __restrict torque = kd.torque;
  Vec3* __restrict springs = kd.springs;
  double* __restrict fz = kd.fz;
  const double R = kd.R, mu = kd.mu;
  const LawConstants lc = kd.lc;
  struct Lanes {
    alignas(64) double x[kBatch], y[kBatch], rho2[kBatch], a[kBatch], m[kBatch];
    alignas(64) double vx[kBatch], vy[kBatch], vz[kBatch];
    alignas(64) double wx[kBatch], wy[kBatch], wz[kBatch];
    alignas(64) double sx[kBatch], sy[kBatch], sz[kBatch];  // the spring, then its update
    alignas(64) double nx[kBatch], ny[kBatch], nz[kBatch];  // the normal force
    alignas(64) double fx[kBatch], fy[kBatch], fz[kBatch];  // the tangential force
    alignas(64) double tx[kBatch], ty[kBatch], tz[kBatch];  // n x F_t
    alignas(64) double fn[kBatch], ux[kBatch], uy[kBatch], uz[kBatch];  // no friction: F_n, n
    bool on[kBatch], touch[kBatch];
  } ln;
  for (int cb = c0; cb < c1; cb += kd.laneChunk) {
    const int n = std::min(kd.laneChunk, c1 - cb);
    for (int l = 0; l < n; ++l) {
      asm volatile("");  // one at a time: in lanes these loads would be gathers (pair_kernel.h)
      const int i = cand[cb + l];
      const Vec3 r = pos[i];
      const double rho2 = r.x * r.x + r.y * r.y;
      const double a = kd.radius[i];
      ln.on[l] = kd.present && (kd.flags[i] & kd.sideFlag);
      ln.touch[l] = ln.on[l] && touchesSideWall(rho2, a, R);
      ln.x[l] = r.x; ln.y[l] = r.y; ln.rho2[l] = rho2; ln.a[l] = a; ln.m[l] = kd.mass[i];
      const Vec3 v = vel[i], w = omega[i];
      ln.vx[l] = v.x; ln.vy[l] = v.y; ln.vz[l] = v.z;
      ln.wx[l] = w.x; ln.wy[l] = w.y; ln.wz[l] = w.z;
      if constexpr (WF) {
        const Vec3 s = springs[i];
        ln.sx[l] = s.x; ln.sy[l] = s.y; ln.sz[l] = s.z;
      }
    }
    for (int l = 0; l < n; ++l) {
      const SideWallGeometry gw = sideWallGeometry(ln.x[l], ln.y[l], ln.rho2[l], Vec3{ln.vx[l], ln.vy[l], ln.vz[l]},
                                                   Vec3{ln.wx[l], ln.wy[l], ln.wz[l]}, ln.a[l], R, vWall);
      const Vec3 nrm = gw.n;
      Vec3 s{};
      if constexpr (WF) s = {ln.sx[l], ln.sy[l], ln.sz[l]};
      const ContactResult c = contactForce<L, WF, true>(gw.delta, nrm, gw.vrel, ln.m[l], mu, lc, s);
      // The force in parts, put together in pass C as the scalar form rounds it (laneForce).
      if constexpr (WF) {
        ln.nx[l] = c.normal.x; ln.ny[l] = c.normal.y; ln.nz[l] = c.normal.z;
        ln.fx[l] = c.tangential.x; ln.fy[l] = c.tangential.y; ln.fz[l] = c.tangential.z;
        ln.tx[l] = c.nxFt.x; ln.ty[l] = c.nxFt.y; ln.tz[l] = c.nxFt.z;
        ln.sx[l] = s.x; ln.sy[l] = s.y; ln.sz[l] = s.z;
      } else {
        ln.fn[l] = c.fnSigned;
        ln.ux[l] = nrm.x; ln.uy[l] = nrm.y; ln.uz[l] = nrm.z;
      }
    }
    for (int l = 0; l < n; ++l) {
      const int i = cand[cb + l];
      Vec3 F = force[i], T{};
      if constexpr (Rot) T = torque[i];
      fz[i] = 0;
      if (ln.touch[l]) {
        const Vec3 f = laneForce<WF>(ln, l);
        F += f;
        if constexpr (WF) {
          T -= ln.a[l] * Vec3{ln.tx[l], ln.ty[l], ln.tz[l]};
          springs[i] = {ln.sx[l], ln.sy[l], ln.sz[l]};
        }
        fz[i] = f.z;
      } else if (ln.on[l]) {
        if constexpr (WF) springs[i] = {};
      }
      floor(i, kd.flags[i], F, T);
      force[i] = F;
      if constexpr (Rot) torque[i] = T;
    }
  }
}

}  // namespace silodem
