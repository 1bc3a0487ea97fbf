// Interface for forces that are not element forces (contact, in the contact stage). The Stepper
// calls add_forces once per step after the element forces, with the positions x^n and the
// velocities v^(n-1/2). One virtual call per step, never per element.
#pragma once

#include "gouge/element/node_view.hpp"

namespace gouge {

struct State;

class ForceContributor {
 public:
  virtual ~ForceContributor() = default;
  // Adds forces to view.fx/fy. dt is the time step (for history updates).
  virtual void add_forces(const State& state, const NodeView& view, double dt) = 0;
  // Potential energy stored by the contributor at the positions of the last add_forces (J).
  virtual double potential_energy() const { return 0.0; }
  // Energy dissipated in the last call (J), e.g. frictional work; added to the ledger.
  virtual double dissipated_last_step() const { return 0.0; }
  // Called by Stepper::step after it has updated the positions (state.step is then the new step
  // count). max_move (m) bounds how far any node moved in that step (dt times the largest nodal
  // speed; infinite if a velocity is not finite), e.g. to skip a Verlet-skin check.
  virtual void after_update(const State& /*state*/, double /*max_move*/) {}
};

}  // namespace gouge
