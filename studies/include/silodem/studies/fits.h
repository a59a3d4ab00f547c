#pragma once
// Least-squares fits of a vertical stress profile sigma_zz(z) to the Janssen and the
// Vanel-Clement forms (docs/physics.md, "Measurements"). Plain functions: arrays and a typed setup
// in, a result out; a fit that cannot be made returns ok = false and says why, it never throws.
#include <limits>
#include <string>
#include <vector>

#include "silodem/studies/results/stress_laws.h"

namespace silodem::studies {

// What the fit is told rather than what it finds. Depth is z0 - z; only points with
// depthMin <= depth <= depthMax are used, so the caller keeps the base region out by
// choosing depthMax (e.g. z0 - baseTop - 2 d).
struct ProfileFitSetup {
  double z0 = std::numeric_limits<double>::quiet_NaN();   // pile height, d
  double rho = std::numeric_limits<double>::quiet_NaN();  // volumetric density, m/d^3
  double g = 1;                  // gravity, g
  double muWall = 0.5;           // wall friction, enters kappa only
  double cylinderRadius = 10;    // R, d; enters kappa only
  double depthMin = 0;           // d
  double depthMax = std::numeric_limits<double>::infinity();  // d
  int minPoints = 5;             // fewer usable points than this: ok = false
  int maxEvaluations = 2000;     // per Levenberg-Marquardt start
};

// When ok is false the numbers may still hold the rejected estimate, for diagnosis only.
struct ProfileFit {
  bool ok = false;
  std::string reason;            // why ok is false; empty when ok
  std::string model;             // "janssen", "janssen-reversed" or "vanel-clement"
  double l = std::numeric_limits<double>::quiet_NaN();         // decay length, d
  double lErr = std::numeric_limits<double>::quiet_NaN();
  double kappa = std::numeric_limits<double>::quiet_NaN();     // R / (2 mu_w l), 1
  double kappaErr = std::numeric_limits<double>::quiet_NaN();  // first-order from lErr
  double a = std::numeric_limits<double>::quiet_NaN();         // hydrostatic depth (VC only), d
  double aErr = std::numeric_limits<double>::quiet_NaN();
  double covAL = std::numeric_limits<double>::quiet_NaN();     // cov(a, l) (VC only), d^2
  double rmsResidual = std::numeric_limits<double>::quiet_NaN();  // sqrt(SSR / n), mg/d^2
  int n = 0;                     // points used
  double depthMin = std::numeric_limits<double>::quiet_NaN();  // smallest depth used, d
  double depthMax = std::numeric_limits<double>::quiet_NaN();  // largest depth used, d
  double z0 = std::numeric_limits<double>::quiet_NaN();        // echoed from the setup
  double rho = std::numeric_limits<double>::quiet_NaN();       // echoed from the setup
};

// sigma_zz(z) = rho g l [1 - exp(-(z0 - z)/l)], l free.
// Uncertainties: covariance (J^T J)^-1 s^2 with s^2 = SSR / (n - p).
ProfileFit fitJanssen(const std::vector<double>& z, const std::vector<double>& sigma,
                      const ProfileFitSetup& setup);

// sigma_zz(z) = rho g l [exp((z0 - z)/l) - 1], l free: the growth length of the stress under a
// wall moving down, with kappa = R / (2 mu_w l) as for Janssen. Same errors and checks.
ProfileFit fitReversedJanssen(const std::vector<double>& z, const std::vector<double>& sigma,
                              const ProfileFitSetup& setup);

// Hydrostatic rho g D for D < a, then rho g (a + l [1 - exp(-(D - a)/l)]); a and l free.
// Several starting values of a are tried and the lowest residual kept. A best fit with a < 0
// (the profile is Janssen-like from the top) or a beyond the deepest point (hydrostatic
// throughout) is reported as ok = false.
ProfileFit fitVanelClement(const std::vector<double>& z, const std::vector<double>& sigma,
                           const ProfileFitSetup& setup);

}  // namespace silodem::studies
