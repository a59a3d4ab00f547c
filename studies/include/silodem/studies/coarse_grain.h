#pragma once
// Continuum fields from the grains and contacts of one snapshot by coarse-graining
// (Goldhirsch 2010; Weinhart, Thornton, Luding and Bokhove 2012, as MercuryDPM does), on an
// axisymmetric (r, z) grid; docs/physics.md, "Coarse-grained fields", has the formulas.
//   density  rho(x)   = sum_i m_i phi(x - x_i)
//   stress   sigma(x) = sum_i m_i v_i (x) v_i phi(x - x_i)
//                     + sum_c sym(F_c (x) b_c) int_0^1 phi(x - x_i + s b_c) ds
//   zeta(x)  = sum_c zeta_c phi(x - x_c) / sum_c phi(x - x_c)   (x_c the contact point)
// with phi a 3D Gaussian of width w, averaged around the axis in closed form (a Bessel
// function), and each tensor taken in the cylindrical frame (e_r, e_theta, e_z) of the point it
// comes from. Compressive stress is positive, the velocity is not reduced by a mean flow: both
// as the slab profile, which the field's average over the cross-section reproduces.
#include "silodem/studies/measurements.h"
#include "silodem/studies/results/coarse_grained_result.h"

namespace silodem::studies {

// How many widths w from a node a source still counts (the config's bound on the grid uses it).
inline constexpr double kCoarseGrainCutoffWidths = 4.0;

struct CoarseGrainOptions {
  double width = 1.0;    // w, d
  double spacing = 0.5;  // grid step in r and z, d
  // Sources farther than cutoffWidths * w from a node in the (r, z) plane are left out, without
  // renormalising: beyond 4 w lies 3e-4 of the weight of a source off the axis, 1.1e-3 on it.
  double cutoffWidths = kCoarseGrainCutoffWidths;
};

// The grid covers r in [0, R + cutoff] and z from the floor - cutoff to the top grain + cutoff,
// so that it holds all of every grain's weight. Values are rounded to 6 significant digits, so
// that result.json holds them exactly. Throws std::invalid_argument for a width or spacing
// that is not positive, or a grid of more than kMaxMapCells nodes (config_bounds.h, which
// refuses such a config before any run).
CoarseGrainedResult coarseGrain(const SnapshotView& s, const CoarseGrainOptions& options = {});

}  // namespace silodem::studies
