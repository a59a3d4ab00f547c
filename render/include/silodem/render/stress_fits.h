#pragma once
// The stress laws the studies fit, evaluated for plotting (g = 1 in reduced units).

namespace silodem::render {

// Janssen: sigma_zz = rho g l [1 - exp(-depth / l)], depth = z0 - z.
// 0 above the surface (depth < 0); NaN for a non-finite or non-positive l.
double janssenStress(double depth, double rho, double l, double g = 1.0);

// Vanel-Clement: hydrostatic rho g depth for depth < a, then
// rho g (a + l [1 - exp(-(depth - a) / l)]). A negative a counts as 0.
double vanelClementStress(double depth, double rho, double l, double a, double g = 1.0);

// Janssen with the wall friction reversed (a wall moving down): rho g l [exp(depth / l) - 1].
// 0 above the surface; NaN for a non-finite or non-positive l.
double reversedJanssenStress(double depth, double rho, double l, double g = 1.0);

}  // namespace silodem::render
