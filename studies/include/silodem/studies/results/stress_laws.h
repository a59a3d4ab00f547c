#pragma once
// The stress laws of a silo, as functions of depth D = z0 - z below the free surface (D <= 0
// gives 0: above the pile). One definition, one argument order (depth, rho, g, then the
// law's lengths), used by the fits (fits.cpp) and by the figures that draw the fitted curves.
// docs/physics.md, "Stress profile fits".
namespace silodem::studies {

// Janssen: rho g l [1 - exp(-D/l)].
double janssenStress(double depth, double rho, double g, double l);
// Vanel-Clement: hydrostatic rho g D for D <= a, then rho g (a + l [1 - exp(-(D - a)/l)]).
double vanelClementStress(double depth, double rho, double g, double a, double l);
// The Janssen balance with the wall friction pointing down (a wall moved down drags the grains
// instead of carrying them): d sigma/dD = rho g + sigma / l, so rho g l [exp(D/l) - 1], which
// grows without bound (the exponent is clamped at 700, far beyond any pile).
double reversedJanssenStress(double depth, double rho, double g, double l);

}  // namespace silodem::studies
