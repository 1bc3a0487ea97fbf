// What changes during a run (DESIGN.md 3): positions, half-step velocities, the step counter and
// the accumulated work and dissipation. With the leap-frog scheme (PHYSICS.md 1.1), after `step`
// steps x holds x^step and v holds v^(step - 1/2).
#pragma once

#include <cstdint>
#include <vector>

namespace gouge {

struct Model;

// Work done on the system and energy removed from it, in J, accumulated step by step as
// sum over steps of dt * (force . vbar) with vbar = (v^(n-1/2) + v^(n+1/2))/2.
struct EnergyLedger {
  double external_work = 0.0;        // nodal forces, edge loads, gravity
  double constraint_work = 0.0;      // reactions at prescribed-velocity nodes
  double damping_dissipation = 0.0;  // mass-proportional damping (PHYSICS.md 1.3)
  double viscous_dissipation = 0.0;  // element viscosity eta D
  double contact_dissipation = 0.0;  // friction (and contact damping), added by contact models
};

struct State {
  std::vector<double> x, y;    // current positions, m
  std::vector<double> vx, vy;  // velocities at the last half step, m/s
  std::uint64_t step = 0;
  double time = 0.0;  // s
  EnergyLedger ledger;

  // Nodes at their reference positions, at rest.
  static State at_rest(const Model& model);
};

}  // namespace gouge
