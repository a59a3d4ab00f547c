#pragma once
// Each grain's stress tensor, for the particle files (snapshot.cpp) and the fields that are
// built from them: the grain's own kinetic part plus its share of the contact virial, over its
// own volume, compressive positive as the slab profile (docs/physics.md):
//   sigma_i = (1/V_i) [ m_i v_i (x) v_i + sum over the contacts c of i: w_c sym(b_c (x) F_c) ],
// w = 1/2 for a pair (each grain takes half of the pair's virial), 1 for a wall contact; b and
// F as in ContactRecord. Summed as V_i sigma_i over the grains of a slab, the zz component is
// exactly the slab profile's numerator: the two are one definition.
#include <vector>

#include "silodem/studies/measurements.h"

namespace silodem::studies {

struct GrainStress {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;  // mg/d^2
};

// One per particle, in the view's order. Throws std::invalid_argument as validate() does.
std::vector<GrainStress> grainStresses(const SnapshotView& s);

}  // namespace silodem::studies
