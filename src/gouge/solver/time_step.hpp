// Stable time step estimate of the explicit scheme (PHYSICS.md 1.4): for every linear triangle
// (3-node element or composite sub-triangle) dt <= (h/c_d)(sqrt(1 + xi^2) - xi), with h the
// smallest height, c_d the dilatational wave speed and xi = eta / (h sqrt(rho (lambda + 2 mu)))
// the damping ratio of the element's highest mode under viscous stress.
#pragma once

#include <string>

namespace gouge {

struct Model;
struct ContactParams;

struct StableStep {
  double dt = 0.0;         // s
  std::string limited_by;  // e.g. "3-node element 17 of body 'bar' (h = 1.2e-4 m, c = 643 m/s)"
};

StableStep element_stable_time_step(const Model& model);
// The same over the sub-triangles of the 6-node composite elements only (infinite without them):
// the limit of the step k dt of their held forces under time.composite_every = k (Stepper).
StableStep composite_stable_time_step(const Model& model);

// Stable time step of the penalty contact springs (PHYSICS.md 1.4): dt <= 2 sqrt(m / k) for every
// node on a boundary edge, with m its lumped mass and k the stiffness it gathers from the target
// points of its boundary edges, k = 2 sum_points w k_p: k_p = A E_p t / H the point spring
// (A = l/n_t, E_p the largest of the body's kind over the pairs of contact.pair_penalty, H the
// height of the edge's own triangle onto the edge: contacts between elements of
// similar size), w = 1 - s or s the node's weight, and the factor 2 for the symmetric two-role
// evaluation (the node also carries the reactions of the other body's points). Bodies without
// boundary edges do not limit it. Uses reference coordinates; the model must be prepared. Take
// min(element, contact) times a safety factor.
StableStep contact_stable_time_step(const Model& model, const ContactParams& params);

}  // namespace gouge
