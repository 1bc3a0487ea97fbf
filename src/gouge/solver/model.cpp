#include "gouge/solver/model.hpp"

#include <cmath>
#include <cstdint>

#include "gouge/core/error.hpp"

namespace gouge {

Index Model::material_index(const std::string& name) const {
  for (Index i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return i;
  }
  fail("no material named '{}'", name);
}

void Model::prepare() {
  if (!(thickness > 0.0) || !std::isfinite(thickness)) fail("thickness = {} m: must be > 0", thickness);
  if (materials.empty()) fail("model has no materials");
  for (const Material& m : materials) validate(m);
  mesh.finalize();
  for (const Body& b : mesh.bodies) {
    if (b.material >= materials.size()) {
      fail("body '{}' names material {} of {}", b.name, b.material, materials.size());
    }
  }
  laws.clear();
  for (const Material& m : materials) laws.push_back(law_constants(m));

  // Lumped mass: rho A t / 3 to each corner of every linear triangle, composite sub-triangles
  // included (PHYSICS.md 1.2).
  const Index n = mesh.node_count();
  mass.assign(n, 0.0);
  for (Index t = 0; t < mesh.triangles.size(); ++t) {
    const Tri3& tri = mesh.triangles[t];
    const double rho = materials[mesh.bodies[mesh.triangle_body[t]].material].density;
    const double a = signed_area(mesh.reference(tri[0]), mesh.reference(tri[1]), mesh.reference(tri[2]));
    for (Index v : tri) mass[v] += rho * a * thickness / 3.0;
  }
  inverse_mass.resize(n);
  for (Index i = 0; i < n; ++i) inverse_mass[i] = 1.0 / mass[i];

  std::vector<Index> body_law(mesh.bodies.size());
  for (Index b = 0; b < mesh.bodies.size(); ++b) body_law[b] = mesh.bodies[b].material;
  cst = build_cst_set(mesh, body_law);
  composite = build_composite_set(mesh, body_law);

  for (const VelocityConstraint& c : constraints) {
    for (Index v : c.nodes) {
      if (v >= n) fail("constraint '{}' names node {} of {}", c.name, v, n);
    }
    if (!c.constrain_x && !c.constrain_y) fail("constraint '{}' constrains neither x nor y", c.name);
  }
  std::vector<std::uint8_t> taken(n, 0);
  for (const VelocityConstraint& c : constraints) {
    for (Index v : c.nodes)
      taken[v] |= static_cast<std::uint8_t>((c.constrain_x ? 1 : 0) | (c.constrain_y ? 2 : 0));
  }
  for (const RigidGroup& g : rigid_groups) {
    if (g.nodes.empty()) fail("rigid group '{}' has no nodes", g.name);
    if (!g.move_x && !g.move_y) fail("rigid group '{}' moves in neither x nor y", g.name);
    const std::uint8_t bits = static_cast<std::uint8_t>((g.move_x ? 1 : 0) | (g.move_y ? 2 : 0));
    for (Index v : g.nodes) {
      if (v >= n) fail("rigid group '{}' names node {} of {}", g.name, v, n);
      if (taken[v] & bits) {
        fail(
            "rigid group '{}': node {} is also constrained in the same direction by another constraint or "
            "group",
            g.name, v);
      }
      taken[v] |= bits;
    }
  }
  for (const NodalForce& f : nodal_forces) {
    for (Index v : f.nodes) {
      if (v >= n) fail("nodal force '{}' names node {} of {}", f.name, v, n);
    }
  }
  for (const EdgeLoad& l : edge_loads) {
    for (Index e : l.edges) {
      if (e >= mesh.boundary_edges.size())
        fail("edge load '{}' names edge {} of {}", l.name, e, mesh.boundary_edges.size());
    }
  }
}

double Model::body_mass(Index body) const {
  const Body& b = mesh.bodies[body];
  double m = 0.0;
  for (Index v = b.node_begin; v < b.node_end; ++v) m += mass[v];
  return m;
}

double Model::total_mass() const {
  double m = 0.0;
  for (double v : mass) m += v;
  return m;
}

}  // namespace gouge
