#include "gouge/solver/stepper.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "gouge/core/error.hpp"
#include "gouge/core/ordered_sum.hpp"

namespace gouge {

namespace {
// Node loops run on one thread below this many nodes (an OpenMP team costs more than it saves).
constexpr Index parallel_nodes = 8192;
}  // namespace

const char* StepTimings::name(int phase) {
  static constexpr const char* names[count] = {"zero forces", "3-node elements", "composite elements",
                                               "contact",     "loads, groups",   "integration",
                                               "sampling",    "after update"};
  return phase >= 0 && phase < count ? names[phase] : "?";
}

double StepTimings::total() const {
  return std::accumulate(seconds.begin(), seconds.end(), 0.0);
}

State State::at_rest(const Model& model) {
  State s;
  s.x = model.mesh.x0;
  s.y = model.mesh.y0;
  s.vx.assign(s.x.size(), 0.0);
  s.vy.assign(s.x.size(), 0.0);
  return s;
}

Stepper::Stepper(const Model& model, State& state, double dt) : model_(model), state_(state), dt_(dt) {
  if (!model.prepared()) fail("stepper: the model is not prepared");
  if (!(dt > 0.0) || !std::isfinite(dt)) fail("time step dt = {} s: must be > 0", dt);
  const Index n = model.mesh.node_count();
  if (state.x.size() != n || state.y.size() != n || state.vx.size() != n || state.vy.size() != n) {
    fail("stepper: the state has {} nodes, the model {}", state.x.size(), n);
  }
  fx_.assign(n, 0.0);
  fy_.assign(n, 0.0);
  if (!model.nodal_forces.empty() || !model.edge_loads.empty()) {
    fx_ext_.assign(n, 0.0);
    fy_ext_.assign(n, 0.0);
  }
  fixed_.assign(n, 0);
  vx_set_.assign(n, 0.0);
  vy_set_.assign(n, 0.0);
  rx_.assign(n, 0.0);
  ry_.assign(n, 0.0);
  for (const VelocityConstraint& c : model.constraints) {
    for (Index v : c.nodes) {
      if (c.constrain_x) {
        fixed_[v] |= 1;
        vx_set_[v] = c.vx;
      }
      if (c.constrain_y) {
        fixed_[v] |= 2;
        vy_set_[v] = c.vy;
      }
    }
  }
  for (const RigidGroup& g : model.rigid_groups) {
    GroupState gs;
    gs.force = g.applied_force;
    for (Index v : g.nodes) {
      gs.mass += model.mass[v];
      fixed_[v] |= static_cast<std::uint8_t>((g.move_x ? 1 : 0) | (g.move_y ? 2 : 0));
    }
    const Index first = g.nodes.front();
    gs.velocity = {state.vx[first], state.vy[first]};
    for (Index v : g.nodes) {
      if ((g.move_x && state.vx[v] != gs.velocity.x) || (g.move_y && state.vy[v] != gs.velocity.y)) {
        fail("rigid group '{}': node {} does not move with node {}", g.name, v, first);
      }
    }
    groups_.push_back(gs);
  }
  node_kind_.resize(n);
  for (Index i = 0; i < n; ++i)
    node_kind_[i] = static_cast<std::uint8_t>(model.mesh.bodies[model.mesh.node_body[i]].kind);
  load_factor_nodal_.assign(model.nodal_forces.size(), 1.0);
  load_factor_edge_.assign(model.edge_loads.size(), 1.0);
  std::vector<std::uint8_t> special(fixed_);
  for (const NodalForce& f : model.nodal_forces) {
    for (Index v : f.nodes) special[v] = 1;
  }
  for (const EdgeLoad& l : model.edge_loads) {
    for (Index e : l.edges) {
      special[model.mesh.boundary_edges[e].a] = 1;
      special[model.mesh.boundary_edges[e].b] = 1;
    }
  }
  for (const Body& b : model.mesh.bodies) {
    if (b.tri6_end > b.tri6_begin) composite_nodes_.push_back({b.node_begin, b.node_end});
  }
  free_mass_ = model.mass;
  for (Index i = 0; i < n; ++i) {
    if (special[i]) {
      special_nodes_.push_back(i);
      free_mass_[i] = 0.0;
    }
  }
}

void Stepper::prepare_split() {
  const int threads = omp_get_max_threads();
  split_threads_ = threads;
  node_thread_.clear();
  block_threads_ = ThreadRuns{};
  cst_split_.reset();
  composite_split_.reset();
  face_split_.reset();
  interior_split_.reset();
  const Index n = model_.mesh.node_count();
  if (threads > 1 && threads <= 255 && n >= parallel_nodes) {
    // Slabs of x at the current positions; the special nodes go to thread 0, which updates them
    // before and after the parallel loop of the integration.
    node_thread_ = node_slabs(state_.x, threads);
    for (Index i : special_nodes_) node_thread_[i] = 0;
    const std::size_t blocks = (static_cast<std::size_t>(n) + move_block - 1) / move_block;
    std::vector<std::uint8_t> block_thread(blocks);
    std::vector<Index> nodes;
    for (std::size_t k = 0; k < blocks; ++k) {
      nodes.clear();
      for (std::size_t i = k * move_block; i < std::min<std::size_t>(n, (k + 1) * move_block); ++i)
        nodes.push_back(static_cast<Index>(i));
      block_thread[k] = majority_owner(nodes, node_thread_, threads);
    }
    block_threads_ = runs_by_owner(block_thread, threads);
    // Only where each thread's nodes lie in a few ranges (the grains numbered column by column,
    // model.node_order = "columns"): with the rows of grains in turn, each thread's nodes are
    // split into many runs, whose ends the other thread's prefetches reach (docs/performance.md,
    // "Where the second thread's time goes"), and the static splits of contiguous halves are
    // faster.
    std::size_t most = 0;
    for (const auto& runs : block_threads_.runs) most = std::max(most, runs.size());
    if (most > max_thread_runs) {
      node_thread_.clear();
      block_threads_ = ThreadRuns{};
    }
  }
  if (!node_thread_.empty()) {
    cst_split_ = split_cst_set(model_.cst, node_thread_, threads);
    composite_split_ = split_composite_set(model_.composite, node_thread_, threads);
    if (face_set_) face_split_ = split_composite_set(*face_set_, node_thread_, threads);
    if (interior_set_) interior_split_ = split_composite_set(*interior_set_, node_thread_, threads);
  }
  for (ForceContributor* c : contributors_)
    c->set_node_threads(node_thread_, node_thread_.empty() ? 0 : threads);
}

void Stepper::set_composite_every(int k, bool hold_surface) {
  if (k < 1) fail("time.composite_every = {}: must be >= 1", k);
  if (k == composite_every_ && hold_surface == hold_surface_) return;
  composite_every_ = k;
  composite_left_ = 0;
  if (k > 1 && (held_fx_.empty() || hold_surface != hold_surface_)) {
    hold_surface_ = hold_surface;
    const Mesh& mesh = model_.mesh;
    const Index n = mesh.node_count();
    held_fx_.assign(n, 0.0);
    held_fy_.assign(n, 0.0);
    predicted_x_.assign(n, 0.0);
    predicted_y_.assign(n, 0.0);
    // The elements with a node on a boundary edge (the layer under the plates' surfaces, where
    // contact acts) every step; the others held.
    std::vector<std::uint8_t> surface(n, 0);
    if (!hold_surface) {
      for (const BoundaryEdge& e : mesh.boundary_edges) surface[e.a] = surface[e.b] = 1;
    }
    std::vector<Index> face, interior;
    for (Index e = 0; e < mesh.tri6.size(); ++e) {
      bool on_surface = false;
      for (Index v : mesh.tri6[e]) on_surface = on_surface || surface[v] != 0;
      (on_surface ? face : interior).push_back(e);
    }
    std::vector<Index> body_law(mesh.bodies.size());
    for (Index b = 0; b < mesh.bodies.size(); ++b) body_law[b] = mesh.bodies[b].material;
    // An empty subset means every element: keep a set only where it has elements.
    face_set_.reset();
    interior_set_.reset();
    if (!face.empty()) face_set_ = build_composite_set(mesh, body_law, face);
    if (!interior.empty()) interior_set_ = build_composite_set(mesh, body_law, interior);
    split_threads_ = 0;  // split the new sets too
  }
}

double Stepper::add_held_composite_forces(const NodeView& v) {
  // The surface layer at every step, at x^n.
  const double face_power = face_set_ ? add_composite_forces(*face_set_, model_.laws, model_.thickness, v,
                                                             face_split_ ? &*face_split_ : nullptr)
                                      : 0.0;
  // On the other steps of the window the zero-forces pass has put the held forces in fx/fy.
  if (composite_left_ > 0) {
    --composite_left_;
    return face_power + held_visc_power_;
  }
  // x^n + (k - 1) dt/2 v^{n-1/2}: the mean of the positions x^n ... x^{n+k-1} at which the k steps
  // would evaluate these forces, to first order in the velocity; with it the k steps give the
  // leap-frog of step k dt for these forces (det 1).
  const double beta = 0.5 * static_cast<double>(composite_every_ - 1) * dt_;
  const double* x = v.x;
  const double* y = v.y;
  const double* vx = v.vx;
  const double* vy = v.vy;
  double* px = predicted_x_.data();
  double* py = predicted_y_.data();
  double* hx = held_fx_.data();
  double* hy = held_fy_.data();
  const ThreadRuns* split = node_split();
  for (const auto& [begin, end] : composite_nodes_) {
#pragma omp parallel if (end - begin >= parallel_nodes)
    for_my_ranges(split, move_block, begin, end, [=](std::size_t b, std::size_t e) {
#pragma omp simd
      for (std::size_t i = b; i < e; ++i) {
        px[i] = x[i] + beta * vx[i];
        py[i] = y[i] + beta * vy[i];
        hx[i] = 0.0;
        hy[i] = 0.0;
      }
    });
  }
  const NodeView p{px, py, vx, vy, hx, hy, v.rate_lag};
  held_visc_power_ = interior_set_ ? add_composite_forces(*interior_set_, model_.laws, model_.thickness, p,
                                                          interior_split_ ? &*interior_split_ : nullptr)
                                   : 0.0;
  // This step's forces started from zero: add them (the next k - 1 steps start from them).
  double* fx = fx_.data();
  double* fy = fy_.data();
  for (const auto& [begin, end] : composite_nodes_) {
#pragma omp parallel if (end - begin >= parallel_nodes)
    for_my_ranges(split, move_block, begin, end, [=](std::size_t b, std::size_t e) {
#pragma omp simd
      for (std::size_t i = b; i < e; ++i) {
        fx[i] += hx[i];
        fy[i] += hy[i];
      }
    });
  }
  composite_left_ = composite_every_ - 1;
  return face_power + held_visc_power_;
}

void Stepper::set_mass_damping(double alpha) {
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) fail("mass damping alpha = {} 1/s: must be >= 0", alpha);
  alpha_ = alpha;
}

void Stepper::set_velocity(const std::string& name, double vx, double vy) {
  for (const VelocityConstraint& c : model_.constraints) {
    if (c.name != name) continue;
    for (Index v : c.nodes) {
      if (c.constrain_x) vx_set_[v] = vx;
      if (c.constrain_y) vy_set_[v] = vy;
    }
    return;
  }
  fail("stepper: no velocity constraint named '{}'", name);
}

Stepper::GroupState& Stepper::group(const std::string& name) {
  for (std::size_t i = 0; i < model_.rigid_groups.size(); ++i) {
    if (model_.rigid_groups[i].name == name) return groups_[i];
  }
  fail("stepper: no rigid group named '{}'", name);
}

void Stepper::set_group_force(const std::string& name, Vec2 force) {
  group(name).force = force;
}

void Stepper::set_group_axis(const std::string& name, int axis, std::optional<double> velocity) {
  if (axis != 0 && axis != 1) fail("stepper: axis {} is not 0 (x) or 1 (y)", axis);
  group(name).locked[axis] = velocity;
}

Vec2 Stepper::group_load(const std::string& name) const {
  for (std::size_t i = 0; i < model_.rigid_groups.size(); ++i) {
    if (model_.rigid_groups[i].name == name) return groups_[i].load;
  }
  fail("stepper: no rigid group named '{}'", name);
}

Vec2 Stepper::group_velocity(const std::string& name) const {
  for (std::size_t i = 0; i < model_.rigid_groups.size(); ++i) {
    if (model_.rigid_groups[i].name == name) return groups_[i].velocity;
  }
  fail("stepper: no rigid group named '{}'", name);
}

// Each rigid group: a = (sum of its nodes' forces + applied force) / group mass, the damped
// leap-frog update of the common velocity, which the node update then imposes like a prescribed
// velocity (so the reactions, and the applied force's work, are booked as constraint work).
void Stepper::advance_rigid_groups(const double* fex, const double* fey) {
  const double c1 = 1.0 - 0.5 * alpha_ * dt_, c2 = 1.0 / (1.0 + 0.5 * alpha_ * dt_);
  for (std::size_t i = 0; i < model_.rigid_groups.size(); ++i) {
    const RigidGroup& g = model_.rigid_groups[i];
    GroupState& gs = groups_[i];
    Vec2 load;
    for (Index v : g.nodes) {
      const double m = model_.mass[v];
      load.x += fx_[v] + m * model_.gravity.x + (fex ? fex[v] : 0.0);
      load.y += fy_[v] + m * model_.gravity.y + (fey ? fey[v] : 0.0);
    }
    gs.load = load;
    const Vec2 f = load + gs.force;
    if (g.move_x)
      gs.velocity.x = gs.locked[0] ? *gs.locked[0] : (c1 * gs.velocity.x + dt_ * f.x / gs.mass) * c2;
    if (g.move_y)
      gs.velocity.y = gs.locked[1] ? *gs.locked[1] : (c1 * gs.velocity.y + dt_ * f.y / gs.mass) * c2;
    for (Index v : g.nodes) {
      if (g.move_x) vx_set_[v] = gs.velocity.x;
      if (g.move_y) vy_set_[v] = gs.velocity.y;
    }
  }
}

void Stepper::set_load_factor(const std::string& name, double factor) {
  for (std::size_t i = 0; i < model_.nodal_forces.size(); ++i) {
    if (model_.nodal_forces[i].name == name) {
      load_factor_nodal_[i] = factor;
      return;
    }
  }
  for (std::size_t i = 0; i < model_.edge_loads.size(); ++i) {
    if (model_.edge_loads[i].name == name) {
      load_factor_edge_[i] = factor;
      return;
    }
  }
  fail("stepper: no load named '{}'", name);
}

Vec2 Stepper::reaction(const std::string& name) const {
  for (const VelocityConstraint& c : model_.constraints) {
    if (c.name != name) continue;
    Vec2 r;
    for (Index v : c.nodes) r += Vec2{rx_[v], ry_[v]};
    return r;
  }
  for (const RigidGroup& g : model_.rigid_groups) {
    if (g.name != name) continue;
    Vec2 r;
    for (Index v : g.nodes) r += Vec2{rx_[v], ry_[v]};
    return r;
  }
  fail("stepper: no velocity constraint or rigid group named '{}'", name);
}

// Velocities v^{n-1/2} with positions x^n: the viscous rates are taken at x^{n-1/2} (NodeView).
NodeView Stepper::view() {
  return {state_.x.data(), state_.y.data(), state_.vx.data(), state_.vy.data(),
          fx_.data(),      fy_.data(),      0.5 * dt_};
}

void Stepper::apply_loads(double* fx, double* fy) {
  const double t = model_.thickness;
  for (std::size_t i = 0; i < model_.nodal_forces.size(); ++i) {
    const NodalForce& f = model_.nodal_forces[i];
    const double s = load_factor_nodal_[i];
    for (Index v : f.nodes) {
      fx[v] += s * f.force.x;
      fy[v] += s * f.force.y;
    }
  }
  for (std::size_t i = 0; i < model_.edge_loads.size(); ++i) {
    const EdgeLoad& l = model_.edge_loads[i];
    const double s = load_factor_edge_[i];
    for (Index e : l.edges) {
      const BoundaryEdge& be = model_.mesh.boundary_edges[e];
      const double nx = state_.y[be.b] - state_.y[be.a];
      const double ny = state_.x[be.a] - state_.x[be.b];
      const double len = std::sqrt(nx * nx + ny * ny);
      // Uniform value: half of the edge's resultant to each node (PHYSICS.md 2.5).
      const double gx = 0.5 * s * t * (-l.pressure * nx + l.traction.x * len);
      const double gy = 0.5 * s * t * (-l.pressure * ny + l.traction.y * len);
      fx[be.a] += gx;
      fy[be.a] += gy;
      fx[be.b] += gx;
      fy[be.b] += gy;
    }
  }
}

double Stepper::strain_energy() const {
  return cst_strain_energy(model_.cst, model_.laws, model_.thickness, state_.x.data(), state_.y.data()) +
         composite_strain_energy(model_.composite, model_.laws, model_.thickness, state_.x.data(),
                                 state_.y.data());
}

double Stepper::kinetic_energy_half_step() const {
  const Index n = model_.mesh.node_count();
  auto term = [&](Index i) {
    return 0.5 * model_.mass[i] * (state_.vx[i] * state_.vx[i] + state_.vy[i] * state_.vy[i]);
  };
  if (n < parallel_nodes) {
    double ke = 0.0;
    for (Index i = 0; i < n; ++i) ke += term(i);
    return ke;
  }
  return ordered_sum(Index{0}, n, term);
}

void Stepper::step(bool sample) {
  using clock = std::chrono::steady_clock;
  clock::time_point last;
  if (timing_) last = clock::now();
  auto mark = [&](StepTimings::Phase phase) {
    if (!timing_) return;
    const clock::time_point now = clock::now();
    timings_.seconds[phase] += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  const Index n = model_.mesh.node_count();
  if (omp_get_max_threads() != split_threads_) prepare_split();
  const ThreadRuns* split = node_split();
  double* fx = fx_.data();
  double* fy = fy_.data();
  if (composite_every_ > 1 && composite_left_ > 0) {
    // Held composite forces: the plates' nodes start from them instead of zero (the same sums as
    // zero plus them), so that no separate pass adds them. held_fx_ is zero at every other node;
    // one loop over all nodes keeps the split among the threads of the integration's loop.
    const double* hx = held_fx_.data();
    const double* hy = held_fy_.data();
#pragma omp parallel if (n >= parallel_nodes)
    for_my_ranges(split, move_block, 0, n, [=](std::size_t b, std::size_t e) {
#pragma omp simd
      for (std::size_t i = b; i < e; ++i) {
        fx[i] = hx[i];
        fy[i] = hy[i];
      }
    });
  } else {
#pragma omp parallel if (n >= parallel_nodes)
    for_my_ranges(split, move_block, 0, n, [=](std::size_t b, std::size_t e) {
      std::fill(fx + b, fx + e, 0.0);
      std::fill(fy + b, fy + e, 0.0);
    });
  }
  mark(StepTimings::zero_forces);
  const NodeView v = view();
  double visc_power =
      add_cst_forces(model_.cst, model_.laws, model_.thickness, v, cst_split_ ? &*cst_split_ : nullptr);
  mark(StepTimings::cst);
  visc_power += composite_every_ == 1
                    ? add_composite_forces(model_.composite, model_.laws, model_.thickness, v,
                                           composite_split_ ? &*composite_split_ : nullptr)
                    : add_held_composite_forces(v);
  mark(StepTimings::composite);
  double contact_dissipation = 0.0, contact_potential = 0.0;
  for (ForceContributor* c : contributors_) {
    c->add_forces(state_, v, dt_);
    contact_dissipation += c->dissipated_last_step();
    if (sample) contact_potential += c->potential_energy();
  }
  mark(StepTimings::contributors);
  const bool loads = !fx_ext_.empty();
  if (loads) {
    std::fill(fx_ext_.begin(), fx_ext_.end(), 0.0);
    std::fill(fy_ext_.begin(), fy_ext_.end(), 0.0);
    apply_loads(fx_ext_.data(), fy_ext_.data());
  }
  mark(StepTimings::loads);
  const double strain = sample ? strain_energy() : 0.0;
  mark(StepTimings::sampling);
  if (!groups_.empty())
    advance_rigid_groups(loads ? fx_ext_.data() : nullptr, loads ? fy_ext_.data() : nullptr);

  if (sample) {
    vx_old_ = state_.vx;
    vy_old_ = state_.vy;
  }
  mark(StepTimings::loads);
  const double dt = dt_, alpha = alpha_;
  const double c1 = 1.0 - 0.5 * alpha * dt, c2 = 1.0 / (1.0 + 0.5 * alpha * dt);
  const double gx = model_.gravity.x, gy = model_.gravity.y;
  const double* mass = model_.mass.data();
  const double* inv = model_.inverse_mass.data();
  const double* fex = loads ? fx_ext_.data() : nullptr;
  const double* fey = loads ? fy_ext_.data() : nullptr;
  const std::uint8_t* fixed = fixed_.data();
  double* x = state_.x.data();
  double* y = state_.y.data();
  double* vx = state_.vx.data();
  double* vy = state_.vy.data();
  // One node's update with loads, gravity, damping and prescribed components: v^{n+1/2} in vxn/vyn,
  // the mean velocity over the step in bx/by, the reaction power added to `reaction`; returns the
  // external power. Both integration paths below use it, so that they round alike.
  auto full_update = [=, this](Index i, double& reaction, double& vxn, double& vyn, double& bx, double& by) {
    const double m = mass[i];
    const double ex = m * gx + (loads ? fex[i] : 0.0);
    const double ey = m * gy + (loads ? fey[i] : 0.0);
    const double fxi = fx[i] + ex, fyi = fy[i] + ey;
    const double vxo = vx[i], vyo = vy[i];
    vxn = (c1 * vxo + dt * fxi * inv[i]) * c2;
    vyn = (c1 * vyo + dt * fyi * inv[i]) * c2;
    if (fixed[i] & 1) {
      vxn = vx_set_[i];
      const double r = m * (vxn - vxo) / dt + 0.5 * alpha * m * (vxn + vxo) - fxi;
      rx_[i] = r;
      reaction += r * 0.5 * (vxo + vxn);
    }
    if (fixed[i] & 2) {
      vyn = vy_set_[i];
      const double r = m * (vyn - vyo) / dt + 0.5 * alpha * m * (vyn + vyo) - fyi;
      ry_[i] = r;
      reaction += r * 0.5 * (vyo + vyn);
    }
    bx = 0.5 * (vxo + vxn);
    by = 0.5 * (vyo + vyn);
    return ex * bx + ey * by;
  };
  double ext_power = 0.0, reaction_power = 0.0, damping_power = 0.0, kinetic = 0.0;
  // The largest |v^{n+1/2}|^2 of any node (a max reduction, nearly free in the loops below) and the
  // sum of them all (non-finite as soon as one velocity is): dt |v|max bounds every node's move
  // in this step, for the contributors' skin checks (ForceContributor::after_update).
  double speed2_max = 0.0, speed2_sum = 0.0;
  // Without gravity or sampling, only the constrained and loaded nodes add to the external and
  // reaction power sums (and no kinetic energy is needed). Those nodes are done first, with the
  // arithmetic of the full loop below in its ascending node order (the same sums on one thread),
  // their new velocities and positions kept aside; then every node takes the free update in a SIMD
  // loop that reads only f, 1/m, v and x (no loads or prescribed values, no branches), and with
  // damping also the mass with the special nodes' set to 0, for the damping power; then the kept
  // values are put back. Positions and velocities are bitwise those of the full loop; the damping
  // power is summed in another order (rounding), as are the power sums on several threads.
  if (gx == 0.0 && gy == 0.0 && !sample) {
    const std::size_t ns = special_nodes_.size();
    special_values_.resize(4 * ns);
    double* kept = special_values_.data();
    for (std::size_t k = 0; k < ns; ++k) {
      const Index i = special_nodes_[k];
      double vxn, vyn, bx, by;
      ext_power += full_update(i, reaction_power, vxn, vyn, bx, by);
      if (alpha != 0.0) damping_power += alpha * mass[i] * (bx * bx + by * by);
      const double v2 = vxn * vxn + vyn * vyn;
      speed2_max = std::max(speed2_max, v2);
      speed2_sum += v2;
      kept[4 * k] = vxn;
      kept[4 * k + 1] = vyn;
      kept[4 * k + 2] = x[i] + dt * vxn;
      kept[4 * k + 3] = y[i] + dt * vyn;
    }
    if (alpha == 0.0) {
      // By blocks of move_block nodes, with each block's largest speed for the contributors'
      // bounds (StepMoves).
      const std::size_t nn = n;
      const std::size_t blocks = (nn + move_block - 1) / move_block;
      block_speed2_.resize(blocks);
      double* block = block_speed2_.data();
#pragma omp parallel reduction(max : speed2_max) reduction(+ : speed2_sum) if (n >= parallel_nodes)
      // The constants and arrays by value: captured by reference, a store to the arrays could
      // change them for all the compiler knows, and the loop would neither keep them in registers
      // nor vectorise.
      for_my_items(split, 1, 0, blocks, [=, &speed2_max, &speed2_sum](std::size_t k) {
        const std::size_t i0 = k * move_block, len = std::min(nn - i0, move_block);
        double* bvx = vx + i0;
        double* bvy = vy + i0;
        double* bx = x + i0;
        double* by = y + i0;
        const double* bfx = fx + i0;
        const double* bfy = fy + i0;
        const double* binv = inv + i0;
        double w = 0.0, sum = 0.0;
#pragma omp simd reduction(max : w) reduction(+ : sum)
        for (std::size_t i = 0; i < len; ++i) {
          // The free update of the full loop with zero gravity and no load: f + (m * 0 + 0) = f.
          const double vxn = (c1 * bvx[i] + dt * bfx[i] * binv[i]) * c2;
          const double vyn = (c1 * bvy[i] + dt * bfy[i] * binv[i]) * c2;
          const double v2 = vxn * vxn + vyn * vyn;
          w = w > v2 ? w : v2;
          sum += v2;
          bvx[i] = vxn;
          bvy[i] = vyn;
          bx[i] += dt * vxn;
          by[i] += dt * vyn;
        }
        block[k] = w;
        speed2_max = speed2_max > w ? speed2_max : w;
        speed2_sum += sum;
      });
    } else {
      const double* free_mass = free_mass_.data();
      double damping_free = 0.0;
#pragma omp parallel for simd schedule(simd : static) reduction(+ : damping_free, speed2_sum) \
    reduction(max : speed2_max) if (n >= parallel_nodes)
      for (Index i = 0; i < n; ++i) {
        const double vxo = vx[i], vyo = vy[i];
        const double vxn = (c1 * vxo + dt * fx[i] * inv[i]) * c2;
        const double vyn = (c1 * vyo + dt * fy[i] * inv[i]) * c2;
        const double v2 = vxn * vxn + vyn * vyn;
        speed2_max = speed2_max > v2 ? speed2_max : v2;
        speed2_sum += v2;
        const double bx = 0.5 * (vxo + vxn), by = 0.5 * (vyo + vyn);
        damping_free += alpha * free_mass[i] * (bx * bx + by * by);
        vx[i] = vxn;
        vy[i] = vyn;
        x[i] += dt * vxn;
        y[i] += dt * vyn;
      }
      damping_power += damping_free;
    }
    for (std::size_t k = 0; k < ns; ++k) {
      const Index i = special_nodes_[k];
      vx[i] = kept[4 * k];
      vy[i] = kept[4 * k + 1];
      x[i] = kept[4 * k + 2];
      y[i] = kept[4 * k + 3];
      if (alpha == 0.0) {  // their speeds in their blocks' bounds
        const double v2 = kept[4 * k] * kept[4 * k] + kept[4 * k + 1] * kept[4 * k + 1];
        double& b = block_speed2_[i / move_block];
        b = b > v2 ? b : v2;
      }
    }
  } else {
#pragma omp parallel for schedule(static) \
    reduction(+ : ext_power, reaction_power, damping_power, kinetic, speed2_sum) reduction(max : speed2_max) \
    if (n >= parallel_nodes)
    for (Index i = 0; i < n; ++i) {
      const double m = mass[i];
      double vxn, vyn, bx, by;
      ext_power += full_update(i, reaction_power, vxn, vyn, bx, by);
      const double s2 = vxn * vxn + vyn * vyn;
      speed2_max = std::max(speed2_max, s2);
      speed2_sum += s2;
      const double v2 = bx * bx + by * by;
      damping_power += alpha * m * v2;
      kinetic += 0.5 * m * v2;
      vx[i] = vxn;
      vy[i] = vyn;
      x[i] += dt * vxn;
      y[i] += dt * vyn;
    }
  }
  mark(StepTimings::integration);

  EnergyLedger inc;
  inc.external_work = dt * ext_power;
  inc.constraint_work = dt * reaction_power;
  inc.damping_dissipation = dt * damping_power;
  inc.viscous_dissipation = dt * visc_power;
  inc.contact_dissipation = contact_dissipation;
  EnergyLedger& led = state_.ledger;
  if (sample) {
    // Work up to t_n: everything before this step plus half of this step's increment.
    EnergySample s;
    s.step = state_.step;
    s.time = state_.time;
    s.kinetic = kinetic;
    s.strain = strain;
    s.contact_potential = contact_potential;
    for (Index i = 0; i < n; ++i) {
      const double bx = 0.5 * (vx_old_[i] + vx[i]), by = 0.5 * (vy_old_[i] + vy[i]);
      s.kinetic_by_kind[node_kind_[i]] += 0.5 * mass[i] * (bx * bx + by * by);
    }
    s.ledger.external_work = led.external_work + 0.5 * inc.external_work;
    s.ledger.constraint_work = led.constraint_work + 0.5 * inc.constraint_work;
    s.ledger.damping_dissipation = led.damping_dissipation + 0.5 * inc.damping_dissipation;
    s.ledger.viscous_dissipation = led.viscous_dissipation + 0.5 * inc.viscous_dissipation;
    s.ledger.contact_dissipation = led.contact_dissipation + 0.5 * inc.contact_dissipation;
    const double net = s.ledger.external_work + s.ledger.constraint_work - s.ledger.damping_dissipation -
                       s.ledger.viscous_dissipation - s.ledger.contact_dissipation;
    if (!have_initial_) {
      initial_total_ = s.total() - net;
      have_initial_ = true;
    }
    s.balance_residual = s.total() - initial_total_ - net;
    sample_ = s;
  }
  mark(StepTimings::sampling);
  led.external_work += inc.external_work;
  led.constraint_work += inc.constraint_work;
  led.damping_dissipation += inc.damping_dissipation;
  led.viscous_dissipation += inc.viscous_dissipation;
  led.contact_dissipation += inc.contact_dissipation;
  state_.step += 1;
  state_.time += dt;
  // Every node moved by dt v^{n+1/2} in this step: dt |v|max bounds the moves (infinite if a
  // velocity is not finite, so that a contributor falls back to its exact check).
  StepMoves moves;
  moves.max_move = std::isfinite(speed2_sum) ? dt * std::sqrt(speed2_max) : INFINITY;
  moves.dt = dt;
  if (gx == 0.0 && gy == 0.0 && !sample && alpha == 0.0) {
    moves.block_speed2 = block_speed2_.data();
    moves.block = move_block;
  }
  for (ForceContributor* c : contributors_) c->after_update(state_, moves);
  mark(StepTimings::after_update);
  if (timing_) {
    ++timings_.steps;
    if (sample) ++timings_.sampled_steps;
  }
}

void Stepper::save(Blob& b) const {
  b.doubles["stepper_alpha"] = {alpha_};
  b.doubles["stepper_dt"] = {dt_};
  b.doubles["stepper_vx_set"] = vx_set_;
  b.doubles["stepper_vy_set"] = vy_set_;
  b.doubles["stepper_rx"] = rx_;
  b.doubles["stepper_ry"] = ry_;
  b.doubles["stepper_load_factor_nodal"] = load_factor_nodal_;
  b.doubles["stepper_load_factor_edge"] = load_factor_edge_;
  b.doubles["stepper_initial_total"] = {initial_total_};
  b.ints["stepper_have_initial"] = {have_initial_ ? 1 : 0};
  std::vector<double> g;
  std::vector<std::int64_t> locks;
  for (const GroupState& s : groups_) {
    g.insert(g.end(), {s.force.x, s.force.y, s.velocity.x, s.velocity.y, s.load.x, s.load.y,
                       s.locked[0].value_or(0.0), s.locked[1].value_or(0.0)});
    locks.push_back(s.locked[0].has_value() ? 1 : 0);
    locks.push_back(s.locked[1].has_value() ? 1 : 0);
  }
  b.doubles["stepper_groups"] = g;
  b.ints["stepper_group_locks"] = locks;
  // The multi-rate window (set_composite_every): k, the steps left and the held forces.
  b.ints["stepper_composite_window"] = {composite_every_, composite_left_};
  if (composite_every_ > 1) {
    b.doubles["stepper_composite_held_fx"] = held_fx_;
    b.doubles["stepper_composite_held_fy"] = held_fy_;
    b.doubles["stepper_composite_visc_power"] = {held_visc_power_};
  }
}

void Stepper::restore(const Blob& b, bool other_dt) {
  auto copy = [&](const char* name, std::vector<double>& to) {
    const auto& from = b.get_doubles(name);
    if (from.size() != to.size())
      fail("checkpoint: '{}' has {} values, the model needs {}", name, from.size(), to.size());
    to = from;
  };
  const bool same_dt = b.get_double("stepper_dt") == dt_;
  if (!same_dt && !other_dt) {
    fail("checkpoint: written with dt = {} s, the run has dt = {} s", b.get_double("stepper_dt"), dt_);
  }
  alpha_ = b.get_double("stepper_alpha");
  copy("stepper_vx_set", vx_set_);
  copy("stepper_vy_set", vy_set_);
  copy("stepper_rx", rx_);
  copy("stepper_ry", ry_);
  copy("stepper_load_factor_nodal", load_factor_nodal_);
  copy("stepper_load_factor_edge", load_factor_edge_);
  initial_total_ = b.get_double("stepper_initial_total");
  have_initial_ = b.get_int("stepper_have_initial") != 0;
  const auto& g = b.get_doubles("stepper_groups");
  const auto& locks = b.get_ints("stepper_group_locks");
  if (g.size() != 8 * groups_.size() || locks.size() != 2 * groups_.size()) {
    fail("checkpoint: rigid groups do not match the model");
  }
  for (std::size_t i = 0; i < groups_.size(); ++i) {
    GroupState& s = groups_[i];
    const double* v = g.data() + 8 * i;
    s.force = {v[0], v[1]};
    s.velocity = {v[2], v[3]};
    s.load = {v[4], v[5]};
    s.locked[0] = locks[2 * i] ? std::optional<double>(v[6]) : std::nullopt;
    s.locked[1] = locks[2 * i + 1] ? std::optional<double>(v[7]) : std::nullopt;
  }
  // The multi-rate window goes on where it was if the checkpoint was written with this run's k
  // (set_composite_every before restore); otherwise (or from a checkpoint without it) a new window
  // starts at the next step.
  composite_left_ = 0;
  const auto window = b.ints.find("stepper_composite_window");
  if (same_dt && window != b.ints.end() && window->second.size() == 2 &&
      window->second[0] == composite_every_ && composite_every_ > 1) {
    copy("stepper_composite_held_fx", held_fx_);
    copy("stepper_composite_held_fy", held_fy_);
    held_visc_power_ = b.get_double("stepper_composite_visc_power");
    composite_left_ = static_cast<int>(window->second[1]);
    if (composite_left_ < 0 || composite_left_ > composite_every_)
      fail("checkpoint: composite window of {} steps out of range", composite_left_);
  }
}

void Stepper::check_health() const {
  const Mesh& mesh = model_.mesh;
  for (Index i = 0; i < mesh.node_count(); ++i) {
    if (!std::isfinite(state_.x[i]) || !std::isfinite(state_.y[i]) || !std::isfinite(state_.vx[i]) ||
        !std::isfinite(state_.vy[i])) {
      fail("unstable at step {} (t = {:.6g} s): node {} of body '{}' has a non-finite position or velocity",
           state_.step, state_.time, i, mesh.bodies[mesh.node_body[i]].name);
    }
  }
  for (Index t = 0; t < mesh.triangles.size(); ++t) {
    const Tri3& tri = mesh.triangles[t];
    const double a = signed_area({state_.x[tri[0]], state_.y[tri[0]]}, {state_.x[tri[1]], state_.y[tri[1]]},
                                 {state_.x[tri[2]], state_.y[tri[2]]});
    if (!(a > 0.0)) {
      const Index b = mesh.triangle_body[t];
      const Body& body = mesh.bodies[b];
      if (mesh.triangle_composite[t] >= 0) {
        fail(
            "unstable at step {} (t = {:.6g} s): composite element {} of body '{}' is inverted (sub-triangle "
            "area {:.3e} m^2)",
            state_.step, state_.time, mesh.triangle_composite[t], body.name, a);
      }
      fail("unstable at step {} (t = {:.6g} s): 3-node element {} of body '{}' is inverted (area {:.3e} m^2)",
           state_.step, state_.time, body.tri3_begin + (t - body.triangle_begin), body.name, a);
    }
  }
}

}  // namespace gouge
