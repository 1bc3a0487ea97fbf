// A Model is everything about a simulation that does not change while it runs (DESIGN.md 3):
// the mesh, the materials, the out-of-plane thickness, lumped masses, the element kernel data,
// constraints and loads. Build the mesh and the lists, then call prepare().
#pragma once

#include <string>
#include <vector>

#include "gouge/core/vec2.hpp"
#include "gouge/element/composite.hpp"
#include "gouge/element/cst.hpp"
#include "gouge/material/material.hpp"
#include "gouge/mesh/mesh.hpp"

namespace gouge {

// Prescribed velocity on a node set, per component (PHYSICS.md 1.1). A fixed node is a prescribed
// velocity of zero. The values may be changed during a run (Stepper::set_velocity).
struct VelocityConstraint {
  std::string name;
  std::vector<Index> nodes;
  bool constrain_x = false;
  bool constrain_y = false;
  double vx = 0.0;  // m/s
  double vy = 0.0;  // m/s
};

// Nodes that move together as one rigid body in x and/or y under the sum of the forces on them
// plus an applied force: the fault model's loading bar with the plate face it carries (PHYSICS.md
// 1.1, proposal: the bar keeps its shape and the load stays exactly the applied one). The nodes'
// other components may be prescribed by a VelocityConstraint. All nodes must start with the same
// velocity in the moving components.
struct RigidGroup {
  std::string name;
  std::vector<Index> nodes;
  bool move_x = false;
  bool move_y = true;
  Vec2 applied_force;  // N, whole thickness; may be changed during a run (Stepper::set_group_force)
};

// A force on every node of a set (N per node).
struct NodalForce {
  std::string name;
  std::vector<Index> nodes;
  Vec2 force;
};

// Pressure (Pa, positive pushes into the body) or traction (Pa, force per current area) on a set of
// boundary edges, in the current configuration (follower load), consistent nodal weights of
// PHYSICS.md 2.5 for a uniform value.
struct EdgeLoad {
  std::string name;
  std::vector<Index> edges;  // indices into Mesh::boundary_edges
  double pressure = 0.0;     // Pa
  Vec2 traction;             // Pa
};

struct Model {
  Mesh mesh;
  std::vector<Material> materials;
  double thickness = 1e-3;  // out-of-plane thickness, m
  Vec2 gravity;             // body force per unit mass, m/s^2

  std::vector<VelocityConstraint> constraints;
  std::vector<RigidGroup> rigid_groups;
  std::vector<NodalForce> nodal_forces;
  std::vector<EdgeLoad> edge_loads;

  // Filled by prepare().
  std::vector<LawConstants> laws;          // one per material
  std::vector<double> mass, inverse_mass;  // lumped, kg
  CstSet cst;
  CompositeSet composite;

  // Finalizes the mesh (validating it), checks materials and bodies, computes lumped masses
  // (PHYSICS.md 1.2) and the kernel data. Throws gouge::Error on bad input.
  void prepare();
  bool prepared() const { return !mass.empty(); }

  Index material_index(const std::string& name) const;  // throws if unknown
  const Material& body_material(Index body) const { return materials[mesh.bodies[body].material]; }
  double body_mass(Index body) const;
  double total_mass() const;
};

}  // namespace gouge
