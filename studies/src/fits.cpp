// Janssen and Vanel-Clement fits of sigma_zz(depth) by Levenberg-Marquardt (Eigen's MINPACK
// port). The decay length is searched as u = log l so that no trial step can make l <= 0;
// uncertainties are computed afterwards in the physical parameters (a, l).
#include "silodem/studies/results/number_text.h"
#include "silodem/studies/fits.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numeric>

namespace silodem::studies {

namespace {

// exp(50) d is far beyond any pile: a search that runs there has found a hydrostatic profile.
constexpr double kMaxLogL = 50;
// A decay length longer than this many times the deepest point cannot be told from
// hydrostatic pressure with the data at hand.
constexpr double kHydrostaticFactor = 100;
// A decay length below this fraction of the depth span means the model collapsed onto zero.
constexpr double kCollapseFactor = 1e-3;
// exp(700) is near the largest double: the reversed form is clamped there, far beyond any pile.
constexpr double kMaxReversedExponent = 700;
const char* const kSingular = "parameters not determined by the data (singular J^T J)";

std::string num(double v) { return formatNumber(v, 6); }

// 1 - exp(-x) without cancellation for small x.
double oneMinusExp(double x) { return -std::expm1(-x); }

struct Points {
  Eigen::VectorXd depth, sigma;
  int n() const { return static_cast<int>(depth.size()); }
};

// Selects the points of the depth range and checks everything a fit needs. Returns false
// with out.reason set when the data cannot be fitted.
bool collect(const std::vector<double>& z, const std::vector<double>& sigma,
             const ProfileFitSetup& setup, int parameters, Points& pts, ProfileFit& out) {
  out.z0 = setup.z0;
  out.rho = setup.rho;
  if (z.size() != sigma.size()) {
    out.reason = "z has " + std::to_string(z.size()) + " values but sigma has " +
                 std::to_string(sigma.size());
    return false;
  }
  if (!std::isfinite(setup.z0) || !std::isfinite(setup.rho) || !(setup.rho > 0) ||
      !std::isfinite(setup.g) || !(setup.g > 0)) {
    out.reason = "setup needs finite z0, rho > 0 and g > 0 (z0 = " + num(setup.z0) +
                 ", rho = " + num(setup.rho) + ", g = " + num(setup.g) + ")";
    return false;
  }
  if (!(setup.muWall > 0) || !(setup.cylinderRadius > 0)) {
    out.reason = "setup needs muWall > 0 and cylinderRadius > 0 for kappa (muWall = " +
                 num(setup.muWall) + ", cylinderRadius = " + num(setup.cylinderRadius) + ")";
    return false;
  }
  if (std::isnan(setup.depthMin) || std::isnan(setup.depthMax) ||
      !(setup.depthMin <= setup.depthMax)) {
    out.reason = "depth range [" + num(setup.depthMin) + ", " + num(setup.depthMax) +
                 "] is empty";
    return false;
  }
  std::vector<double> d, s;
  for (size_t k = 0; k < z.size(); ++k) {
    if (!std::isfinite(z[k])) {
      out.reason = "non-finite z at index " + std::to_string(k);
      return false;
    }
    double depth = setup.z0 - z[k];
    if (depth < setup.depthMin || depth > setup.depthMax) continue;
    if (!std::isfinite(sigma[k])) {
      out.reason = "non-finite sigma at z = " + num(z[k]);
      return false;
    }
    d.push_back(depth);
    s.push_back(sigma[k]);
  }
  int needed = std::max(setup.minPoints, parameters + 1);
  if (static_cast<int>(d.size()) < needed) {
    out.reason = "too few points in the depth range [" + num(setup.depthMin) + ", " +
                 num(setup.depthMax) + "]: " + std::to_string(d.size()) + ", need " +
                 std::to_string(needed);
    return false;
  }
  // Sorted by depth so that the start heuristics can walk down the pile.
  std::vector<size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d[a] < d[b]; });
  pts.depth.resize(d.size());
  pts.sigma.resize(d.size());
  for (size_t k = 0; k < order.size(); ++k) {
    pts.depth[k] = d[order[k]];
    pts.sigma[k] = s[order[k]];
  }
  out.n = pts.n();
  out.depthMin = pts.depth.minCoeff();
  out.depthMax = pts.depth.maxCoeff();
  if (!(pts.sigma.mean() > 0)) {
    out.reason = "no positive (compressive) stress in the depth range";
    return false;
  }
  if (!(out.depthMax > out.depthMin)) {
    out.reason = "all points at one depth";
    return false;
  }
  return true;
}

// Mean stress of the deepest fifth of the points: the start for the saturation value.
double deepMean(const Points& p) {
  int k = std::max(3, p.n() / 5);
  k = std::min(k, p.n());
  return p.sigma.tail(k).mean();
}

// Residuals model - data and their Jacobian in the search variables.
// Janssen: x = [u]; Vanel-Clement: x = [a, u]; l = exp(u).
struct ProfileFunctor {
  const Points& p;
  double rg;  // rho g
  bool vc;
  bool reversed = false;  // the Janssen form with the wall friction reversed (x = [u])

  int values() const { return p.n(); }
  int inputs() const { return vc ? 2 : 1; }

  double a(const Eigen::VectorXd& x) const { return vc ? x[0] : 0.0; }
  double l(const Eigen::VectorXd& x) const {
    return std::exp(std::clamp(x[vc ? 1 : 0], -kMaxLogL, kMaxLogL));
  }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    double av = a(x), lv = l(x);
    for (int k = 0; k < p.n(); ++k) {
      double model = vc ? vanelClementStress(p.depth[k], 1.0, rg, av, lv)
                        : reversed ? reversedJanssenStress(p.depth[k], 1.0, rg, lv)
                                   : janssenStress(p.depth[k], 1.0, rg, lv);
      f[k] = model - p.sigma[k];
    }
    return 0;
  }

  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jac) const {
    double av = a(x), lv = l(x);
    double u = x[vc ? 1 : 0];
    // Beyond the clamp the model no longer depends on u.
    double dldu = (std::abs(u) < kMaxLogL) ? lv : 0.0;
    for (int k = 0; k < p.n(); ++k) {
      double D = p.depth[k];
      double da = 0, dl = 0;
      if (reversed && D > 0) {
        // d/dl of rg l (e^x - 1), x = D/l: rg (e^x - 1 - x e^x).
        const double xx = std::min(D / lv, kMaxReversedExponent);
        dl = rg * (std::expm1(xx) - xx * std::exp(xx));
      } else if (D > 0 && D > av) {
        double xx = (D - av) / lv;
        double e = std::exp(-xx);
        da = rg * oneMinusExp(xx);
        dl = rg * (oneMinusExp(xx) - xx * e);
      }
      if (vc) {
        jac(k, 0) = da;
        jac(k, 1) = dl * dldu;
      } else {
        jac(k, 0) = dl * dldu;
      }
    }
    return 0;
  }
};

bool acceptable(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  // 1-4: converged; 6-8: tolerances cannot be met because the residual cannot shrink
  // further (typical for exact data): the point is a minimum to machine precision.
  return s == RelativeReductionTooSmall || s == RelativeErrorTooSmall ||
         s == RelativeErrorAndReductionTooSmall || s == CosinusTooSmall || s == FtolTooSmall ||
         s == XtolTooSmall || s == GtolTooSmall;
}

std::string statusText(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case ImproperInputParameters: return "improper input parameters";
    case TooManyFunctionEvaluation: return "too many function evaluations";
    case UserAsked: return "stopped";
    default: return "status " + std::to_string(static_cast<int>(s));
  }
}

struct Attempt {
  bool converged = false;
  std::string status;
  Eigen::VectorXd x;
  double ssr = std::numeric_limits<double>::infinity();
};

Attempt minimizeFrom(const ProfileFunctor& functor, Eigen::VectorXd x, int maxEvaluations) {
  ProfileFunctor f = functor;
  Eigen::LevenbergMarquardt<ProfileFunctor> lm(f);
  lm.parameters.maxfev = maxEvaluations;
  lm.parameters.ftol = 1e-14;
  lm.parameters.xtol = 1e-14;
  Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(x);
  Attempt at;
  at.x = x;
  at.status = statusText(status);
  at.converged = acceptable(status) && x.allFinite();
  if (at.converged) {
    Eigen::VectorXd r(functor.values());
    functor(x, r);
    at.ssr = r.squaredNorm();
  }
  return at;
}

// Fills l, a, kappa and the residual from the best search point, and their errors in the
// physical parameters (a, l): cov = (J^T J)^-1 SSR / (n - p). Returns false, errors left NaN,
// when J^T J is singular.
bool finish(const ProfileFunctor& functor, const Attempt& best, const ProfileFitSetup& setup,
            ProfileFit& out) {
  const int p = functor.inputs();
  const int n = functor.values();
  double lv = functor.l(best.x);
  double av = functor.a(best.x);
  Eigen::MatrixXd jac(n, p);
  // Jacobian in (a, l): the search Jacobian divided by dl/du = l in the l column.
  Eigen::VectorXd xs = best.x;
  xs[p - 1] = std::log(lv);
  functor.df(xs, jac);
  jac.col(p - 1) /= lv;
  double dof = n - p;
  double s2 = best.ssr / dof;
  Eigen::MatrixXd jtj = jac.transpose() * jac;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jtj);
  double evMax = eig.eigenvalues().maxCoeff(), evMin = eig.eigenvalues().minCoeff();
  out.l = lv;
  out.kappa = setup.cylinderRadius / (2 * setup.muWall * lv);
  out.rmsResidual = std::sqrt(best.ssr / n);
  if (functor.vc) out.a = av;
  if (!(evMin > 1e-14 * evMax) || !(evMax > 0)) return false;
  Eigen::MatrixXd cov = jtj.inverse() * s2;
  out.lErr = std::sqrt(cov(p - 1, p - 1));
  out.kappaErr = out.kappa * out.lErr / lv;
  if (functor.vc) {
    out.aErr = std::sqrt(cov(0, 0));
    out.covAL = cov(0, 1);
  }
  return true;
}

// Rejects decay lengths the data cannot support; sets the reason.
void checkDecayLength(ProfileFit& f) {
  double span = f.depthMax - f.depthMin;
  if (!(f.l > 0)) {
    f.reason = "non-physical decay length l = " + num(f.l);
  } else if (f.l < kCollapseFactor * span) {
    f.reason = "decay length l = " + num(f.l) + " d collapsed to zero: the profile is not of this form";
  } else if (f.l > kHydrostaticFactor * f.depthMax) {
    f.reason = "decay length l = " + num(f.l) + " d is unbounded: the profile is hydrostatic over "
               "the depth range";
  }
}

// A one-length form (Janssen, reversed Janssen) fitted from each starting l, the lowest
// residual kept; fills `out` and says in out.reason why it is not ok.
void fitLength(const ProfileFunctor& functor, std::initializer_list<double> starts, const ProfileFitSetup& setup,
               ProfileFit& out) {
  Attempt best;
  std::string lastStatus;
  for (double l : starts) {
    Eigen::VectorXd x(1);
    x[0] = std::log(l);
    Attempt at = minimizeFrom(functor, x, setup.maxEvaluations);
    lastStatus = at.status;
    if (at.converged && at.ssr < best.ssr) best = at;
  }
  if (!best.converged) {
    out.reason = "did not converge (" + lastStatus + ")";
    return;
  }
  bool regular = finish(functor, best, setup, out);
  checkDecayLength(out);
  if (out.reason.empty() && !regular) out.reason = kSingular;
  out.ok = out.reason.empty();
}

}  // namespace

ProfileFit fitJanssen(const std::vector<double>& z, const std::vector<double>& sigma,
                      const ProfileFitSetup& setup) {
  ProfileFit out;
  out.model = "janssen";
  Points pts;
  if (!collect(z, sigma, setup, 1, pts, out)) return out;
  ProfileFunctor functor{pts, setup.rho * setup.g, false};

  // Start from l = saturation / (rho g), and a factor 3 either side in case the profile has
  // not saturated (or has overshot) within the range.
  double l0 = deepMean(pts) / functor.rg;
  if (!(l0 > 0)) l0 = out.depthMax;
  fitLength(functor, {l0, l0 / 3, l0 * 3}, setup, out);
  return out;
}

ProfileFit fitReversedJanssen(const std::vector<double>& z, const std::vector<double>& sigma,
                              const ProfileFitSetup& setup) {
  ProfileFit out;
  out.model = "janssen-reversed";
  Points pts;
  if (!collect(z, sigma, setup, 1, pts, out)) return out;
  ProfileFunctor functor{pts, setup.rho * setup.g, false, true};
  // The growth length is somewhere below the depth range: start from a few fractions of it.
  const double D = out.depthMax;
  fitLength(functor, {0.1 * D, 0.3 * D, D, 3 * D}, setup, out);
  return out;
}

ProfileFit fitVanelClement(const std::vector<double>& z, const std::vector<double>& sigma,
                           const ProfileFitSetup& setup) {
  ProfileFit out;
  out.model = "vanel-clement";
  Points pts;
  if (!collect(z, sigma, setup, 2, pts, out)) return out;
  ProfileFunctor functor{pts, setup.rho * setup.g, true};

  // Where the profile first falls clearly below hydrostatic: a start for a.
  double aDepart = 0;
  for (int k = 0; k < pts.n(); ++k) {
    double hydro = functor.rg * pts.depth[k];
    if (k >= 2 && pts.depth[k] > 0 && pts.sigma[k] < 0.85 * hydro) break;
    aDepart = std::max(0.0, pts.depth[k]);
  }
  double sat = deepMean(pts) / functor.rg;  // a + l when saturated
  std::vector<double> starts = {aDepart};
  for (double frac : {0.0, 0.05, 0.15, 0.3, 0.5, 0.7}) starts.push_back(frac * out.depthMax);

  Attempt best;
  std::string lastStatus;
  for (double a0 : starts) {
    double l0 = std::max(sat - a0, 0.05 * out.depthMax);
    Eigen::VectorXd x(2);
    x << a0, std::log(l0);
    Attempt at = minimizeFrom(functor, x, setup.maxEvaluations);
    lastStatus = at.status;
    if (at.converged && at.ssr < best.ssr) best = at;
  }
  if (!best.converged) {
    out.reason = "did not converge from any start (" + lastStatus + ")";
    return out;
  }
  bool regular = finish(functor, best, setup, out);
  checkDecayLength(out);
  if (out.reason.empty() && out.a < 0) {
    out.reason = "non-physical a = " + num(out.a) + " +- " + num(out.aErr) +
                 " d < 0: the profile is Janssen-like from the top; use the Janssen fit";
  } else if (out.reason.empty() && out.a >= out.depthMax) {
    out.reason = "a = " + num(out.a) + " d reaches the deepest point (" + num(out.depthMax) +
                 " d): the profile is hydrostatic over the depth range";
  }
  if (out.reason.empty() && !regular) out.reason = kSingular;
  out.ok = out.reason.empty();
  return out;
}

}  // namespace silodem::studies
