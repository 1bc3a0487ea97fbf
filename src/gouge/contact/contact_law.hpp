// The laws of the triangle-to-point penalty contact of G18 (PHYSICS.md 4.2), as small pure
// functions: kinematics and parameters in, force (and updated history) out. SI units; forces in N
// for the out-of-plane thickness t.
#pragma once

#include <array>
#include <cmath>

#include "gouge/core/vec2.hpp"

namespace gouge {

// Barycentric coordinates lambda_i of point p in the counter-clockwise triangle (x0, x1, x2):
// lambda_i = h_i / H_i, the signed distance of p from the edge opposite vertex i over the height
// onto that edge (PHYSICS.md 4.2 item 2). They sum to 1 and are all positive inside.
inline std::array<double, 3> barycentric(Vec2 x0, Vec2 x1, Vec2 x2, Vec2 p) {
  const double inv = 1.0 / cross(x1 - x0, x2 - x0);
  return {cross(x2 - x1, p - x1) * inv, cross(x0 - x2, p - x2) * inv, cross(x1 - x0, p - x0) * inv};
}

// The vertex whose barycentric coordinate is smallest: the contacting edge e* of PHYSICS.md 4.2
// item 3 is the edge opposite it, from vertex (i+1)%3 to (i+2)%3. Ties go to the lower index.
// Selects instead of branching (which vertex it is follows no pattern).
inline int smallest_coordinate(const std::array<double, 3>& lambda) {
  const bool one = lambda[1] < lambda[0];
  const double low = one ? lambda[1] : lambda[0];
  const bool two = lambda[2] < low;
  return two ? 2 : static_cast<int>(one);
}

// Position of target point k (0-based) of n on the edge a -> b: the midpoint rule
// s_k = (k + 1/2)/n (PHYSICS.md 4.2 item 1).
inline double target_point_parameter(int k, int n) {
  return (k + 0.5) / n;
}

// Normal penalty force of a target point (G18 eq. 2): f_N = A E_p (h/H) t, with A = l_t/n_t the
// length the point stands for, h/H = lambda_min its normalised penetration into the contactor.
// It acts on the target point along the outward unit normal of the contacting edge (N).
inline double penalty_normal_force(double tributary_length, double penalty, double lambda_min,
                                   double thickness) {
  return tributary_length * penalty * lambda_min * thickness;
}

// Energy of the point spring k_p = A E_p t / H at penetration h = lambda_min H: (1/2) k_p h^2
// = (1/2) A E_p t H lambda_min^2 (J). The normal force is its gradient while e* does not change.
inline double penalty_energy(double tributary_length, double penalty, double lambda_min, double height,
                             double thickness) {
  return 0.5 * tributary_length * penalty * thickness * height * lambda_min * lambda_min;
}

// Coulomb friction with an elastic tangential spring and a return map (G18 eqs. 3-4; PHYSICS.md
// 4.2 item 5). slip_old is the accumulated relative tangential displacement d of the target point
// against the contactor (m, along the tangent t_T = n_N rotated by +90 degrees), slip_rate the
// relative tangential velocity v_r = (v_target - v_contactor) . t_T (m/s). The spring stiffness is
// k_t = A E_p t / l_c (N/m), the cap mu f_N. The force on the target point is -force t_T.
struct FrictionUpdate {
  double force = 0.0;  // f_T, with the sign of d (N)
  double slip = 0.0;   // updated d (m)
  bool sliding = false;
};
inline FrictionUpdate friction_update(double slip_old, double slip_rate, double dt, double stiffness,
                                      double cap) {
  FrictionUpdate u;
  const double d = slip_old + slip_rate * dt;  // eq. 3
  const double trial = stiffness * d;          // A E_p d / l_c (times t)
  if (std::fabs(trial) > cap) {                // eq. 4 with the return map
    u.force = std::copysign(cap, d);
    u.slip = cap > 0.0 ? u.force / stiffness : 0.0;
    u.sliding = true;
  } else {
    u.force = trial;
    u.slip = d;
  }
  return u;
}

}  // namespace gouge
