#include "silodem/studies/coarse_grain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "silodem/studies/config_bounds.h"

namespace silodem::studies {

namespace {

constexpr double kPi = 3.14159265358979323846;

// exp(-x) I_0(x) for x >= 0 (Abramowitz and Stegun 9.8.1 and 9.8.2: errors below 1.6e-7 and
// 1.9e-7 of I_0 and of sqrt(x) exp(-x) I_0, a relative 5e-7 at most):
// the azimuthal average of a Gaussian over a ring, without the overflow of I_0 alone.
double scaledBesselI0(double x) {
  if (x < 3.75) {
    const double t = (x / 3.75) * (x / 3.75);
    const double i0 = 1.0 + t * (3.5156229 + t * (3.0899424 + t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813)))));
    return i0 * std::exp(-x);
  }
  const double t = 3.75 / x;
  return (0.39894228 + t * (0.01328592 + t * (0.00225319 + t * (-0.00157565 + t * (0.00916281 +
          t * (-0.02057706 + t * (0.02635537 + t * (-0.01647633 + t * 0.00392377)))))))) / std::sqrt(x);
}

double round6(double v) {
  if (!std::isfinite(v)) return v;
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return std::strtod(b, nullptr);
}

// A symmetric tensor in the cylindrical frame of the point it acts at.
struct Cylindrical {
  double rr = 0, tt = 0, zz = 0, rz = 0;
};

// sym(a (x) b) in the frame of the point (x, y): e_r = (x, y)/rho; on the axis, where e_r has no
// direction, rr and tt share the horizontal part.
Cylindrical cylindrical(const Vec3& a, const Vec3& b, double x, double y) {
  const double rho = std::hypot(x, y);
  Cylindrical c;
  c.zz = a.z * b.z;
  if (rho < 1e-12) {
    c.rr = c.tt = 0.5 * (a.x * b.x + a.y * b.y);
    c.rz = 0.0;
    return c;
  }
  const double ex = x / rho, ey = y / rho;  // e_r; e_theta = (-ey, ex)
  const double ar = a.x * ex + a.y * ey, br = b.x * ex + b.y * ey;
  const double at = -a.x * ey + a.y * ex, bt = -b.x * ey + b.y * ex;
  c.rr = ar * br;
  c.tt = at * bt;
  c.rz = 0.5 * (ar * b.z + a.z * br);
  return c;
}

class Grid {
 public:
  Grid(const SnapshotView& s, const CoarseGrainOptions& o) : w_(o.width), h_(o.spacing), cut_(o.cutoffWidths * o.width) {
    double zLow = s.floorZ, zHigh = s.floorZ;
    for (size_t i = 0; i < s.pos.size(); ++i) {
      zLow = std::min(zLow, s.pos[i].z - s.radius[i]);
      zHigh = std::max(zHigh, s.pos[i].z + s.radius[i]);
    }
    nr_ = static_cast<size_t>(std::ceil((s.cylinderRadius + cut_) / h_));
    // Anchored at the floor, reaching below it by whole steps: every snapshot of a run then has
    // the same nodes, whatever the lowest grain does, so fields can be subtracted node by node.
    z0_ = s.floorZ - cut_ - h_ * std::ceil(std::max(0.0, s.floorZ - zLow) / h_);
    nz_ = static_cast<size_t>(std::ceil((zHigh + cut_ - z0_) / h_));
    if (static_cast<double>(nr_) * static_cast<double>(nz_) > kMaxMapCells)
      throw std::invalid_argument("coarse-graining grid of " + std::to_string(nr_) + " x " + std::to_string(nz_) +
                                  " nodes: more than kMaxMapCells; use a larger spacing");
    // The 3D Gaussian's normalisation; the ring average adds exp(-x) I_0(x) (scaledBesselI0).
    norm_ = 1.0 / std::pow(2.0 * kPi * w_ * w_, 1.5);
    wr_.resize(nr_);
    wz_.resize(nz_);
  }

  size_t nr() const { return nr_; }
  size_t nz() const { return nz_; }
  double r(size_t k) const { return (k + 0.5) * h_; }
  double z(size_t l) const { return z0_ + (l + 0.5) * h_; }
  double width() const { return w_; }
  double cutoff() const { return cut_; }

  // Adds `weight` times the ring-averaged kernel of a source at (rho, zs) to every node within
  // the cutoff, through add(k, l, kernel value). The kernel separates into a factor of r and one
  // of z, computed once a source.
  template <class Add>
  void spread(double rho, double zs, double weight, Add&& add) {
    const double inv2w2 = 0.5 / (w_ * w_);
    const long k0 = std::max(0L, static_cast<long>(std::floor((rho - cut_) / h_)));
    const long k1 = std::min(static_cast<long>(nr_) - 1, static_cast<long>(std::ceil((rho + cut_) / h_)));
    const long l0 = std::max(0L, static_cast<long>(std::floor((zs - cut_ - z0_) / h_)));
    const long l1 = std::min(static_cast<long>(nz_) - 1, static_cast<long>(std::ceil((zs + cut_ - z0_) / h_)));
    for (long k = k0; k <= k1; ++k) {
      const double rk = r(k), dr = rk - rho;
      wr_[k] = std::exp(-dr * dr * inv2w2) * scaledBesselI0(rk * rho * 2.0 * inv2w2);
    }
    for (long l = l0; l <= l1; ++l) {
      const double dz = z(l) - zs;
      wz_[l] = std::exp(-dz * dz * inv2w2);
    }
    const double cut2 = cut_ * cut_;
    for (long l = l0; l <= l1; ++l) {
      const double dz = z(l) - zs;
      for (long k = k0; k <= k1; ++k) {
        const double dr = r(k) - rho;
        if (dr * dr + dz * dz > cut2) continue;
        add(static_cast<size_t>(k), static_cast<size_t>(l), weight * norm_ * wr_[k] * wz_[l]);
      }
    }
  }

 private:
  double w_, h_, cut_, z0_ = 0, norm_ = 0;
  size_t nr_ = 0, nz_ = 0;
  std::vector<double> wr_, wz_;
};

}  // namespace

CoarseGrainedResult coarseGrain(const SnapshotView& s, const CoarseGrainOptions& o) {
  if (!(o.width > 0) || !std::isfinite(o.width))
    throw std::invalid_argument("coarse-graining width must be positive, not " + std::to_string(o.width));
  if (!(o.spacing > 0) || !std::isfinite(o.spacing))
    throw std::invalid_argument("coarse-graining spacing must be positive, not " + std::to_string(o.spacing));
  validate(s);
  Grid g(s, o);
  const size_t nr = g.nr(), nz = g.nz();
  auto field = [&] { return CoarseGrainedResult::Field(nz, std::vector<double>(nr, 0.0)); };
  CoarseGrainedResult c;
  c.kernel = "gaussian";
  c.width = g.width();
  c.cutoff = g.cutoff();
  for (size_t k = 0; k < nr; ++k) c.r.push_back(g.r(k));
  for (size_t l = 0; l < nz; ++l) c.z.push_back(g.z(l));
  c.density = field();
  c.sigmaZZ = field();
  c.sigmaRR = field();
  c.sigmaThetaTheta = field();
  c.sigmaRZ = field();
  CoarseGrainedResult::Field zetaSum = field(), zetaWeight = field();

  auto addTensor = [&](const Cylindrical& t) {
    return [&c, t](size_t k, size_t l, double phi) {
      c.sigmaZZ[l][k] += t.zz * phi;
      c.sigmaRR[l][k] += t.rr * phi;
      c.sigmaThetaTheta[l][k] += t.tt * phi;
      c.sigmaRZ[l][k] += t.rz * phi;
    };
  };
  for (size_t i = 0; i < s.pos.size(); ++i) {
    const Vec3 p = s.pos[i], v = s.vel[i];
    const double rho = std::hypot(p.x, p.y);
    g.spread(rho, p.z, s.mass[i], [&](size_t k, size_t l, double phi) { c.density[l][k] += phi; });
    const Cylindrical kinetic = cylindrical(s.mass[i] * v, v, p.x, p.y);
    g.spread(rho, p.z, 1.0, addTensor(kinetic));
  }
  for (const ContactRecord& ct : s.contacts) {
    // The branch from the contact's other end (the partner's centre, or the contact point on a
    // wall) to the centre of i, sampled at the midpoints of segments no longer than w/4.
    const Vec3 end = s.pos[ct.i], start = end - ct.branch;
    const double length = norm(ct.branch);
    const int samples = std::max(2, static_cast<int>(std::ceil(4.0 * length / g.width())));
    for (int m = 0; m < samples; ++m) {
      const Vec3 q = start + ((m + 0.5) / samples) * ct.branch;
      const Cylindrical t = cylindrical(ct.force, ct.branch, q.x, q.y);
      g.spread(std::hypot(q.x, q.y), q.z, 1.0 / samples, addTensor(t));
    }
    const double zeta = contactZeta(ct, s.mu, s.muWall);
    if (!std::isfinite(zeta)) continue;
    // The contact point: on the surface of i, towards its partner or the wall.
    const double a = s.radius[ct.i];
    const Vec3 point = ct.kind == ContactKind::Pair ? end - (a / length) * ct.branch : start;
    g.spread(std::hypot(point.x, point.y), point.z, 1.0, [&](size_t k, size_t l, double phi) {
      zetaSum[l][k] += zeta * phi;
      zetaWeight[l][k] += phi;
    });
  }
  // zeta where the contacts' kernel weight is at least that of one contact a (4w)^3 box: below it
  // the mean is of a few far contacts' tails.
  const double enough = 1.0 / std::pow(4.0 * g.width(), 3);
  c.zeta = field();
  for (size_t l = 0; l < nz; ++l)
    for (size_t k = 0; k < nr; ++k) {
      c.zeta[l][k] = zetaWeight[l][k] >= enough ? zetaSum[l][k] / zetaWeight[l][k] : kNoValue;
      for (auto* f : {&c.density, &c.sigmaZZ, &c.sigmaRR, &c.sigmaThetaTheta, &c.sigmaRZ, &c.zeta})
        (*f)[l][k] = round6((*f)[l][k]);
    }
  return c;
}

}  // namespace silodem::studies
