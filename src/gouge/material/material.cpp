#include "gouge/material/material.hpp"

#include <cmath>

#include "gouge/core/error.hpp"

namespace gouge {

const char* plane_mode_name(PlaneMode mode) {
  return mode == PlaneMode::plane_stress ? "plane_stress" : "plane_strain";
}

const char* stress_law_name(StressLaw law) {
  switch (law) {
    case StressLaw::munjiza:
      return "munjiza";
    case StressLaw::y_compat:
      return "y_compat";
    case StressLaw::neo_hookean:
      return "neo_hookean";
  }
  return "?";
}

PlaneMode parse_plane_mode(const std::string& name, const std::string& key) {
  if (name == "plane_stress") return PlaneMode::plane_stress;
  if (name == "plane_strain") return PlaneMode::plane_strain;
  fail("{} = '{}': allowed values are plane_stress, plane_strain", key, name);
}

StressLaw parse_stress_law(const std::string& name, const std::string& key) {
  for (StressLaw law : {StressLaw::munjiza, StressLaw::y_compat, StressLaw::neo_hookean}) {
    if (name == stress_law_name(law)) return law;
  }
  fail("{} = '{}': allowed values are munjiza, y_compat, neo_hookean", key, name);
}

void validate(const Material& m) {
  const std::string p = "materials." + m.name + ".";
  if (!(m.density > 0.0) || !std::isfinite(m.density)) {
    fail("{}density = {} kg/m^3: must be > 0", p, m.density);
  }
  if (!(m.youngs_modulus > 0.0) || !std::isfinite(m.youngs_modulus)) {
    fail("{}youngs_modulus = {} Pa: must be > 0", p, m.youngs_modulus);
  }
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5)) {
    fail("{}poisson_ratio = {}: must be in (-1, 0.5)", p, m.poisson_ratio);
  }
  if (!(m.viscosity >= 0.0) || !std::isfinite(m.viscosity)) {
    fail("{}viscosity = {} Pa*s: must be >= 0", p, m.viscosity);
  }
}

LawConstants law_constants(const Material& m) {
  const double e = m.youngs_modulus, nu = m.poisson_ratio;
  LawConstants c;
  c.mu = e / (2.0 * (1.0 + nu));
  const double lambda3d = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  c.lambda = m.plane_mode == PlaneMode::plane_strain ? lambda3d : e * nu / (1.0 - nu * nu);
  c.eta = m.viscosity;
  c.law = m.law;
  return c;
}

double effective_lambda(const LawConstants& c) {
  return c.law == StressLaw::y_compat ? 2.0 * c.lambda : c.lambda;
}

double dilatational_wave_speed(const Material& m) {
  const LawConstants c = law_constants(m);
  return std::sqrt((effective_lambda(c) + 2.0 * c.mu) / m.density);
}

double shear_wave_speed(const Material& m) {
  return std::sqrt(law_constants(m).mu / m.density);
}

}  // namespace gouge
