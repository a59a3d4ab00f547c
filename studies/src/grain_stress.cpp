#include "silodem/studies/grain_stress.h"

#include <cmath>

namespace silodem::studies {

namespace {

constexpr double kPi = 3.14159265358979323846;

// w sym(b (x) f) added to s: the symmetric part, since a grain's torque balance holds only on average.
void addVirial(GrainStress& s, const Vec3& b, const Vec3& f, double w) {
  s.xx += w * b.x * f.x;
  s.yy += w * b.y * f.y;
  s.zz += w * b.z * f.z;
  s.xy += w * 0.5 * (b.x * f.y + b.y * f.x);
  s.xz += w * 0.5 * (b.x * f.z + b.z * f.x);
  s.yz += w * 0.5 * (b.y * f.z + b.z * f.y);
}

}  // namespace

std::vector<GrainStress> grainStresses(const SnapshotView& s) {
  validate(s);
  std::vector<GrainStress> out(s.pos.size());
  for (size_t i = 0; i < s.pos.size(); ++i) {
    const Vec3 v = s.vel[i];
    addVirial(out[i], v, s.mass[i] * v, 1.0);
  }
  for (const ContactRecord& c : s.contacts) {
    if (c.kind != ContactKind::Pair) {
      addVirial(out[c.i], c.branch, c.force, 1.0);
      continue;
    }
    // (-b)(-F) = bF: the partner's half is the same product.
    addVirial(out[c.i], c.branch, c.force, 0.5);
    addVirial(out[c.j], c.branch, c.force, 0.5);
  }
  for (size_t i = 0; i < s.pos.size(); ++i) {
    const double volume = 4.0 / 3.0 * kPi * s.radius[i] * s.radius[i] * s.radius[i];
    GrainStress& g = out[i];
    for (double* component : {&g.xx, &g.yy, &g.zz, &g.xy, &g.xz, &g.yz}) *component /= volume;
  }
  return out;
}

}  // namespace silodem::studies
