#pragma once
// A grain's radius and mass terms, read from the arrays or, when every grain is alike (U),
// given as constants. The constants are the values the arrays hold, so both give the same
// bits. Kept by value in a stage's locals: the compiler can then keep it in registers.
namespace silodem {

struct GrainProperties {
  const double* radius;
  const double* invMass;
  const double* invInertia;
  const double* mass;
  int nMobile;  // slots [0, nMobile) are mobile
  double uRadius, uMass, uInvMass, uInvInertia;

  template <bool U> double radiusOf(int k) const { if constexpr (U) return uRadius; else return radius[k]; }
  template <bool U> double massOf(int k) const { if constexpr (U) return uMass; else return mass[k]; }
  template <bool U> double invMassOf(int k) const {
    if constexpr (U) return k < nMobile ? uInvMass : 0.0;
    else return invMass[k];
  }
  template <bool U> double invInertiaOf(int k) const {
    if constexpr (U) return uInvInertia;
    else return invInertia[k];
  }
};

}  // namespace silodem
