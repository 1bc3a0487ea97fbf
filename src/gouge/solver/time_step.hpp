// Stable time step estimate of the explicit scheme (PHYSICS.md 1.4): for every linear triangle
// (3-node element or composite sub-triangle) dt <= (h/c_d)(sqrt(1 + xi^2) - xi), with h the
// smallest height, c_d the dilatational wave speed and xi = eta / (h sqrt(rho (lambda + 2 mu)))
// the damping ratio of the element's highest mode under viscous stress.
#pragma once

#include <string>

namespace gouge {

struct Model;

struct StableStep {
  double dt = 0.0;         // s
  std::string limited_by;  // e.g. "3-node element 17 of body 'bar' (h = 1.2e-4 m, c = 643 m/s)"
};

StableStep element_stable_time_step(const Model& model);

}  // namespace gouge
