#include "silodem/studies/results/stress_laws.h"

#include <algorithm>
#include <cmath>

namespace silodem::studies {

namespace {

// exp(700) is near the largest double.
constexpr double kMaxReversedExponent = 700;

double oneMinusExp(double x) { return -std::expm1(-x); }

}  // namespace

double reversedJanssenStress(double depth, double rho, double g, double l) {
  if (depth <= 0) return 0;
  return rho * g * l * std::expm1(std::min(depth / l, kMaxReversedExponent));
}

double janssenStress(double depth, double rho, double g, double l) {
  if (depth <= 0) return 0;
  return rho * g * l * oneMinusExp(depth / l);
}

double vanelClementStress(double depth, double rho, double g, double a, double l) {
  if (depth <= 0) return 0;
  if (depth <= a) return rho * g * depth;
  return rho * g * (a + l * oneMinusExp((depth - a) / l));
}

}  // namespace silodem::studies
