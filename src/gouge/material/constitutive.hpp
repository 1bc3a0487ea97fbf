// The finite-strain stress laws of PHYSICS.md 2.2 as small pure functions, shared by the 3-node
// and the composite element kernels and by the energy bookkeeping.
//   Cauchy stress       sigma = (mu/J)(B - I) + g(J) I            (tension positive, Pa)
//   energy per ref. area W = (mu/2)(tr B - 2 - 2 ln J) + U(J)     (J/m^3 of reference volume)
// with U'(J) = g(J); the laws differ only in the volumetric pair (g, U), see StressLaw.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>

#include "gouge/core/vec2.hpp"
#include "gouge/material/material.hpp"

namespace gouge {

// ln J for a double or, lane by lane, for a GCC/Clang vector of doubles.
template <class T>
inline T log_lanes(T j) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::log(j);
  } else {
    T r = j;
    for (std::size_t l = 0; l < sizeof(T) / sizeof(double); ++l) r[l] = std::log(j[l]);
    return r;
  }
}

// Volumetric stress g(J) of the law (Pa); J a double or a vector of doubles (lane by lane, with
// the same operations).
template <StressLaw Law, class T>
inline T volumetric_stress(double lambda, T j) {
  if constexpr (Law == StressLaw::munjiza) {
    return 0.5 * lambda * (j - 1.0 / j);
  } else if constexpr (Law == StressLaw::y_compat) {
    return lambda * (j - 1.0 / j);
  } else {
    return lambda * log_lanes(j) / j;
  }
}

inline double volumetric_stress(StressLaw law, double lambda, double j) {
  switch (law) {
    case StressLaw::munjiza:
      return volumetric_stress<StressLaw::munjiza>(lambda, j);
    case StressLaw::y_compat:
      return volumetric_stress<StressLaw::y_compat>(lambda, j);
    case StressLaw::neo_hookean:
      return volumetric_stress<StressLaw::neo_hookean>(lambda, j);
  }
  return 0.0;
}

// Volumetric energy U(J) per unit reference area and thickness, U(1) = 0, U' = g.
inline double volumetric_energy(StressLaw law, double lambda, double j) {
  const double lj = std::log(j);
  switch (law) {
    case StressLaw::munjiza:
      return 0.25 * lambda * (j * j - 1.0 - 2.0 * lj);
    case StressLaw::y_compat:
      return lambda * (0.5 * j * j - lj - 0.5);
    case StressLaw::neo_hookean:
      return 0.5 * lambda * lj * lj;
  }
  return 0.0;
}

// Deviatoric-like (shear) energy (mu/2)(tr B - 2 - 2 ln J) per unit reference area and thickness.
inline double shear_energy(double mu, const Mat2& f) {
  const double trb = f.xx * f.xx + f.xy * f.xy + f.yx * f.yx + f.yy * f.yy;
  return 0.5 * mu * (trb - 2.0 - 2.0 * std::log(det(f)));
}

// Elastic Cauchy stress of the law for deformation gradient F.
inline Mat2 cauchy_stress(const LawConstants& c, const Mat2& f) {
  const double j = det(f);
  const Mat2 b = f * transpose(f);
  const double s = c.mu / j;
  const double g = volumetric_stress(c.law, c.lambda, j);
  return {s * (b.xx - 1.0) + g, s * b.xy, s * b.yx, s * (b.yy - 1.0) + g};
}

// Elastic energy per unit reference area and thickness (J/m^3).
inline double strain_energy_density(const LawConstants& c, const Mat2& f) {
  return shear_energy(c.mu, f) + volumetric_energy(c.law, c.lambda, det(f));
}

}  // namespace gouge
