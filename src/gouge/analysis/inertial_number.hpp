// Inertial number of the sheared gouge (G18 eqs 5-6, PHYSICS.md section 6.8; GDR MiDi 2004):
//   I = gamma_dot d / sqrt(P / rho),   gamma_dot = V / H_m,
// with V the shear velocity (m/s), H_m the model height (m), d the mean grain diameter (m), P the
// normal load (Pa) and rho the grain density (kg/m^3). I << 1e-3 is the quasi-static regime.
// For the paper's values (V = 0.5 mm/s, H_m = 520 mm, d = 1.4 mm, rho = 1150 kg/m^3) this gives
// 4.2e-7 at 12 kPa; G18 prints 1.1e-7 (see PHYSICS.md section 6.8 for the open question).
#pragma once

#include <cmath>

namespace gouge::analysis {

struct InertialNumberInputs {
  double shear_velocity;       // V (m/s)
  double model_height;         // H_m (m)
  double mean_grain_diameter;  // d (m)
  double normal_load;          // P (Pa)
  double grain_density;        // rho (kg/m^3)
};

inline double shear_rate(const InertialNumberInputs& in) {
  return std::abs(in.shear_velocity) / in.model_height;
}

inline double inertial_number(const InertialNumberInputs& in) {
  return shear_rate(in) * in.mean_grain_diameter / std::sqrt(in.normal_load / in.grain_density);
}

}  // namespace gouge::analysis
