// One explicit time step (DESIGN.md 4, PHYSICS.md 1.1 and 1.3):
//   zero forces -> element forces -> other forces (contact) -> loads -> leap-frog update with
//   mass-proportional damping and prescribed velocities -> energy bookkeeping.
// v^{n+1/2} = [(1 - a dt/2) v^{n-1/2} + dt f^n / m] / (1 + a dt/2),  x^{n+1} = x^n + dt v^{n+1/2}.
// Works and dissipations are accumulated with vbar = (v^{n-1/2} + v^{n+1/2})/2, so that
// kinetic (from vbar) + strain energy - work + dissipation stays constant to O(dt^2).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gouge/core/blob.hpp"
#include "gouge/element/node_view.hpp"
#include "gouge/solver/force_contributor.hpp"
#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"

namespace gouge {

// Energies at an integer time t_n (J). balance_residual = (kinetic + strain + contact_potential)
// - (initial total) - external_work - constraint_work + dissipations; zero for an exact integrator.
struct EnergySample {
  std::uint64_t step = 0;
  double time = 0.0;
  double kinetic = 0.0;
  double strain = 0.0;
  double contact_potential = 0.0;
  std::array<double, body_kind_count> kinetic_by_kind{};  // J, indexed by BodyKind
  EnergyLedger ledger;
  double balance_residual = 0.0;
  double total() const { return kinetic + strain + contact_potential; }
};

// Wall time of each phase of Stepper::step, summed over the steps taken while timing is on
// (Stepper::set_timing; bench/step). Phases in step order.
struct StepTimings {
  enum Phase : int {
    zero_forces,   // clearing the force arrays
    cst,           // 3-node element forces
    composite,     // 6-node composite element forces
    contributors,  // contact (skin check, rebuilds, narrow phase, scatter)
    loads,         // nodal and edge loads, rigid-group motion
    integration,   // leap-frog update with damping, prescribed velocities and reactions
    sampling,      // energies of a sample step (strain energy, kinetic energy by body kind)
    after_update,  // contributors' hooks after the update
    count
  };
  static const char* name(int phase);
  std::array<double, count> seconds{};
  std::uint64_t steps = 0, sampled_steps = 0;
  double total() const;
};

class Stepper {
 public:
  // The model must be prepared; dt in s. The state must have the model's node count.
  Stepper(const Model& model, State& state, double dt);

  void add_contributor(ForceContributor& contributor) { contributors_.push_back(&contributor); }
  // Mass-proportional damping coefficient alpha (1/s), C = alpha M.
  void set_mass_damping(double alpha);
  double mass_damping() const { return alpha_; }
  // Changes the prescribed velocity of constraint `name` (m/s; components it does not constrain
  // are ignored).
  void set_velocity(const std::string& name, double vx, double vy);
  // Prescribes the velocity (m/s) of rigid group `name` along axis 0 (x) or 1 (y), or, with
  // std::nullopt, lets it move along that axis under its forces (the default).
  void set_group_axis(const std::string& name, int axis, std::optional<double> velocity);
  // Sets the applied force (N) of rigid group `name`.
  void set_group_force(const std::string& name, Vec2 force);
  // Sum of the forces on the nodes of rigid group `name` in the last step, excluding its applied
  // force (N): what the bodies attached to the group exert on it (for a bar: the plate's push).
  Vec2 group_load(const std::string& name) const;
  // Velocity of rigid group `name` after the last step (m/s).
  Vec2 group_velocity(const std::string& name) const;
  // Scales a load named `name` (edge load pressure/traction or nodal force) by `factor` relative to
  // its value in the model (for ramps).
  void set_load_factor(const std::string& name, double factor);

  // Advances one step. If `sample` is true, the energies at the current time (before the step)
  // are computed and available from last_sample() afterwards.
  void step(bool sample = false);
  const EnergySample& last_sample() const { return sample_; }
  double dt() const { return dt_; }
  const std::vector<ForceContributor*>& contributors() const { return contributors_; }

  // Multi-rate option for the soft bodies meshed with 6-node composite elements (the plates; the
  // configuration key time.composite_every, docs/performance.md "Multi-rate plates"). With k > 1
  // their element forces are computed once every k steps, at the positions predicted for the
  // middle of the k force evaluations they stand for, x^n + (k - 1) dt/2 v^{n-1/2}, and the same
  // forces act in each of those k steps. For a linear element this is the leap-frog update with
  // step k dt for its forces (exact energy-conserving structure, det 1; stable while k dt stays
  // below those elements' own stable limit), while every other force keeps the step dt. k = 1
  // (the default) is the reference path, bit for bit; k > 1 changes the numerics (an option,
  // its error measured in docs/performance.md). Changing k starts a new window at the next step.
  //
  // The elements with a node on a boundary edge (the surface layer, where contact and loads act)
  // are computed every step all the same: a node that contact makes vibrate much faster than
  // 1/(k dt) would otherwise see held forces that correlate with its vibration and do work on
  // it, pumping energy into the undamped plates (docs/performance.md). hold_surface = true holds
  // those too (the pure scheme, for tests).
  void set_composite_every(int k, bool hold_surface = false);
  int composite_every() const { return composite_every_; }

  // Phase timing (two clock reads per phase and step while on; off by default).
  void set_timing(bool on) { timing_ = on; }
  const StepTimings& timings() const { return timings_; }
  void reset_timings() { timings_ = StepTimings{}; }

  // Checks positions and velocities for non-finite values and every element for inversion
  // (J <= 0); throws gouge::Error naming the body, element or node and the step.
  void check_health() const;

  // Forces of the last step (N) and, for constrained components, the reaction forces.
  const std::vector<double>& force_x() const { return fx_; }
  const std::vector<double>& force_y() const { return fy_; }
  // Sum of the reaction forces at the nodes of constraint or rigid group `name` in the last step
  // (N): the force the constraint exerts on those nodes. For a rigid group moving under its forces
  // it is the applied force plus the group's m*a balance (internal redistribution sums to zero).
  Vec2 reaction(const std::string& name) const;

  // The stepper's restart state (damping, prescribed velocities, rigid-group motion, load factors,
  // reactions of the last step, energy reference), exactly.
  void save(Blob& blob) const;
  // A checkpoint written with another dt is refused unless `other_dt` (gouge run --fork --set
  // time.dt): the half-step velocities are then taken as they are, for the new step's half step (a
  // one-off shift of their time by (dt_old - dt)/2), and a multi-rate window starts afresh.
  void restore(const Blob& blob, bool other_dt = false);

  double strain_energy() const;
  double kinetic_energy_half_step() const;  // from v^{n-1/2}

 private:
  void apply_loads(double* fx, double* fy);
  NodeView view();
  // The held composite forces (computed first when the window is used up) added to fx/fy; returns
  // their viscous dissipation rate (W).
  double add_held_composite_forces(const NodeView& v);

  const Model& model_;
  State& state_;
  double dt_;
  double alpha_ = 0.0;
  std::vector<ForceContributor*> contributors_;
  std::vector<double> fx_, fy_;          // total force f^n
  std::vector<double> fx_ext_, fy_ext_;  // loads (only when the model has nodal or edge loads)
  std::vector<std::uint8_t> fixed_;      // bit 0: x prescribed, bit 1: y prescribed
  std::vector<Index> special_nodes_;     // ascending: constrained or loaded (fast integration path)
  std::vector<double> special_values_;   // their v^{n+1/2} and x^{n+1} in the fast path
  static constexpr std::size_t move_block = 64;
  std::vector<double> block_speed2_;     // fast path without damping: |v^{n+1/2}|^2 max per move_block nodes
  std::vector<double> free_mass_;        // nodal mass, 0 at the special nodes (damped fast path)
  std::vector<double> vx_set_, vy_set_;  // prescribed values
  std::vector<double> rx_, ry_;          // reactions of the last step at constrained nodes
  std::vector<double> vx_old_, vy_old_;  // v^{n-1/2} on sample steps (kinetic energy by body kind)
  std::vector<std::uint8_t> node_kind_;
  std::vector<double> load_factor_nodal_, load_factor_edge_;
  struct GroupState {
    double mass = 0.0;
    Vec2 force;                       // applied
    Vec2 velocity;                    // v^{n+1/2} after the last step
    Vec2 load;                        // sum of the node forces in the last step, applied force excluded
    std::optional<double> locked[2];  // prescribed velocity per axis
  };
  GroupState& group(const std::string& name);
  std::vector<GroupState> groups_;
  void advance_rigid_groups(const double* fex, const double* fey);
  double initial_total_ = 0.0;
  bool have_initial_ = false;
  EnergySample sample_;
  bool timing_ = false;
  StepTimings timings_;
  int composite_every_ = 1;
  bool hold_surface_ = false;
  int composite_left_ = 0;  // steps the held composite forces still serve (0: compute them next)
  std::vector<std::array<Index, 2>> composite_nodes_;  // node ranges of the bodies with composite elements
  std::vector<double> held_fx_, held_fy_;              // held forces (N) on those ranges, 0 elsewhere
  std::vector<double> predicted_x_, predicted_y_;      // positions they were computed at (m)
  double held_visc_power_ = 0.0;                       // W
  // The composite elements with a node on a boundary edge (computed every step) and the others
  // (held), built by set_composite_every.
  std::optional<CompositeSet> face_set_, interior_set_;
  // The split of the step's loops among the threads by slabs of x (element/thread_split.hpp), made
  // for teams of split_threads_ threads (prepare_split, when omp_get_max_threads() changes).
  int split_threads_ = 0;
  std::vector<std::uint8_t> node_thread_;  // per node (the special nodes: thread 0, which updates them)
  ThreadRuns block_threads_;               // move blocks (move_block nodes)
  std::optional<CstSplit> cst_split_;
  std::optional<CompositeSplit> composite_split_, face_split_, interior_split_;
  const ThreadRuns* node_split() const { return block_threads_.threads > 1 ? &block_threads_ : nullptr; }
  static constexpr std::size_t max_thread_runs = 4;  // runs of move blocks per thread for the slab split
  void prepare_split();
};

}  // namespace gouge
