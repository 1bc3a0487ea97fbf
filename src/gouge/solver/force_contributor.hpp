// Interface for forces that are not element forces (contact, in the contact stage). The Stepper
// calls add_forces once per step after the element forces, with the positions x^n and the
// velocities v^(n-1/2). One virtual call per step, never per element.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "gouge/element/node_view.hpp"

namespace gouge {

struct State;

// Bounds on the nodes' moves in the step just taken: every node moved at most max_move (m; dt
// times the largest nodal speed; infinite if a velocity is not finite). Where block_speed2 is not
// null, the nodes [k block, (k + 1) block) moved at most dt sqrt(block_speed2[k]) (|v|^2 max of
// the block, m^2/s^2; the Stepper's fast path without damping or sampling gives these).
struct StepMoves {
  double max_move = 0.0;
  double dt = 0.0;
  const double* block_speed2 = nullptr;
  std::size_t block = 0;
};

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
  // count), with bounds on how far the nodes moved in that step, e.g. to skip a Verlet-skin check.
  virtual void after_update(const State& /*state*/, const StepMoves& /*moves*/) {}
  // The thread of each node in the Stepper's loops (element/thread_split.hpp) for teams of
  // `threads` threads; empty: none. A contributor that shares its work among the threads may
  // follow it, so that each thread reads and writes the nodes it updates. Called when it changes.
  virtual void set_node_threads(std::span<const std::uint8_t> /*node_thread*/, int /*threads*/) {}
};

}  // namespace gouge
