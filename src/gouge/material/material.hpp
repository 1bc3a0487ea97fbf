// Material parameters of a body (DESIGN.md section 3) and the constants the element kernels use:
// Lame constants with the plane-stress reduction (PHYSICS.md 2.3) and the choice of stress law
// (PHYSICS.md 2.2). All SI: density kg/m^3, moduli Pa, viscosity Pa*s.
#pragma once

#include <cstdint>
#include <string>

namespace gouge {

enum class PlaneMode : std::uint8_t { plane_stress, plane_strain };

// The hyperelastic Cauchy stress sigma = (mu/J)(B - I) + g(J) I (+ eta D), PHYSICS.md 2.2:
//   munjiza      g = (lambda/2)(J - 1/J)   default: Hooke's law with the physical lambda
//   y_compat     g = lambda (J - 1/J)      Y2D/Y-Geo reading of the input lambda (small-strain
//                                          Lame constant 2*lambda)
//   neo_hookean  g = (lambda/J) ln J       compressible neo-Hookean
enum class StressLaw : std::uint8_t { munjiza, y_compat, neo_hookean };

const char* plane_mode_name(PlaneMode mode);
const char* stress_law_name(StressLaw law);
PlaneMode parse_plane_mode(const std::string& name, const std::string& key);
StressLaw parse_stress_law(const std::string& name, const std::string& key);

struct Material {
  std::string name;
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.0;   // -
  PlaneMode plane_mode = PlaneMode::plane_stress;
  double viscosity = 0.0;  // eta in sigma_visc = eta D, Pa*s
  StressLaw law = StressLaw::munjiza;
};

// Throws gouge::Error naming `materials.<name>.<key>`, the value and the allowed range.
void validate(const Material& m);

// Constants of the stress law: shear modulus mu, the law's lambda (plane-stress reduced
// lambda* = 2 lambda mu / (lambda + 2 mu) = E nu / (1 - nu^2) in plane stress), viscosity eta.
struct LawConstants {
  double mu = 0.0;
  double lambda = 0.0;
  double eta = 0.0;
  StressLaw law = StressLaw::munjiza;
};
LawConstants law_constants(const Material& m);

// Small-strain Lame constant the law actually produces (2*lambda for y_compat).
double effective_lambda(const LawConstants& c);
// Dilatational (P-wave) speed of the 2D continuum, sqrt((lambda_eff + 2 mu)/rho): in plane stress
// with the default law this is sqrt(E / (rho (1 - nu^2))).
double dilatational_wave_speed(const Material& m);
double shear_wave_speed(const Material& m);

}  // namespace gouge
