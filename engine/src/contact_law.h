#pragma once
// The Silbert spring-dashpot law (docs/physics.md) as one inline function, shared by pairs, walls
// and the measurement pass. The normal law and whether friction exists are template
// parameters, so a frictionless or Hookean scene compiles to a loop without the unused work.
#include <cmath>

#include "silodem/engine/contact_params.h"
#include "silodem/engine/vec3.h"

namespace silodem {

struct LawConstants {
  double kn, kt, gamma_n, gamma_t, dt, invDref;
};

struct ContactResult {
  Vec3 force;    // total force on i
  Vec3 nxFt;     // n x F_t; the torque on a sphere of radius a touching here is -a * nxFt
  double fn;     // |F_n|
  double ft;     // |F_t|
  // force = normal + tangential, rounded after each, and normal = fnSigned * n: a caller that
  // needs the parts apart (the kernels' lanes, pair_kernel.h) combines them itself. Unused,
  // they cost nothing.
  Vec3 normal, tangential;
  double fnSigned;
};

// delta > 0: overlap; n: unit normal from the partner to i; vrel: relative surface velocity of
// i with respect to the partner at the contact; shear: the contact's spring (updated when
// UpdateHistory); mu: the friction coefficient of this contact.
template <NormalLaw Law, bool Friction, bool UpdateHistory>
inline ContactResult contactForce(double delta, Vec3 n, Vec3 vrel, double meff, double mu,
                                  const LawConstants& c, Vec3& shear) {
  const double f = (Law == NormalLaw::Hertz) ? std::sqrt(delta * c.invDref) : 1.0;
  const double vn = dot(vrel, n);
  const double fnScalar = f * (c.kn * delta - meff * c.gamma_n * vn);
  ContactResult r;
  r.fn = std::fabs(fnScalar);
  r.force = fnScalar * n;
  r.normal = r.force;
  r.fnSigned = fnScalar;
  if constexpr (!Friction) {
    r.nxFt = {};
    r.ft = 0;
    r.tangential = {};
    return r;
  } else {
    const Vec3 vt = vrel - vn * n;
    Vec3 s = shear;
    if constexpr (UpdateHistory) s += c.dt * vt;
    // Keep the spring in the current tangent plane as the contact rotates (as LAMMPS does).
    s -= dot(s, n) * n;
    Vec3 ft = -f * (c.kt * s + meff * c.gamma_t * vt);
    const double ft2 = norm2(ft);
    const double limit = mu * r.fn;
    if (ft2 > limit * limit) {
      // Coulomb yield: rescale the spring so |F_t| = mu |F_n| exactly.
      const double ftMag = std::sqrt(ft2);
      const double ratio = limit / ftMag;
      if (c.kt > 0) {
        const Vec3 damp = (meff * c.gamma_t / c.kt) * vt;
        s = ratio * (s + damp) - damp;
      }
      ft *= ratio;
      r.ft = limit;
    } else {
      r.ft = std::sqrt(ft2);
    }
    if constexpr (UpdateHistory) shear = s;
    r.force += ft;
    r.tangential = ft;
    r.nxFt = cross(n, ft);
    return r;
  }
}

}  // namespace silodem
