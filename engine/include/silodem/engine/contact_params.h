#pragma once
// Parameters of the Silbert spring-dashpot contact law (docs/physics.md, "Contact law").
// The engine never parses strings: studies/ and app/ validate and fill this struct.

namespace silodem {

enum class NormalLaw { Hooke, Hertz };  // f(x) = 1 or sqrt(x), x = delta/d

struct ContactParams {
  NormalLaw law = NormalLaw::Hooke;
  double kn = 2e5;          // mg/d
  double kt = 2e5 * 2 / 7;  // mg/d, the paper's k_t = (2/7) k_n
  double gamma_n = 50;      // sqrt(g/d)
  double gamma_t = 0;       // sqrt(g/d)
  double mu = 0.5;          // particle-particle friction
  double mu_wall = 0.5;     // particle-side-wall (and floor) friction
  double d_ref = 1.0;       // length that makes the Hertz factor sqrt(delta/d_ref) dimensionless

  // Friction is modelled (tangential springs stored, torques computed) only where it can act.
  bool pairFriction() const { return mu > 0 && (kt > 0 || gamma_t > 0); }
  bool wallFriction() const { return mu_wall > 0 && (kt > 0 || gamma_t > 0); }
};

}  // namespace silodem
