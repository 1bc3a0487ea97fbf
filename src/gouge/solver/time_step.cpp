#include "gouge/solver/time_step.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gouge/contact/contact_law.hpp"
#include "gouge/contact/contact_params.hpp"
#include "gouge/core/error.hpp"
#include "gouge/solver/model.hpp"

namespace gouge {

namespace {

StableStep stable_time_step(const Model& model, bool composite_only) {
  const Mesh& mesh = model.mesh;
  StableStep best{INFINITY, composite_only ? "no composite elements" : "no elements"};
  for (Index t = 0; t < mesh.triangles.size(); ++t) {
    if (composite_only && mesh.triangle_composite[t] < 0) continue;
    const Tri3& tri = mesh.triangles[t];
    const Vec2 p0 = mesh.reference(tri[0]), p1 = mesh.reference(tri[1]), p2 = mesh.reference(tri[2]);
    const double area = signed_area(p0, p1, p2);
    const double longest =
        std::sqrt(std::max({dot(p1 - p0, p1 - p0), dot(p2 - p1, p2 - p1), dot(p0 - p2, p0 - p2)}));
    const double h = 2.0 * area / longest;
    const Index body = mesh.triangle_body[t];
    const Material& m = model.body_material(body);
    const LawConstants c = law_constants(m);
    const double modulus = effective_lambda(c) + 2.0 * c.mu;
    const double speed = std::sqrt(modulus / m.density);
    const double xi = c.eta / (h * std::sqrt(m.density * modulus));
    const double dt = h / speed * (std::sqrt(1.0 + xi * xi) - xi);
    if (dt < best.dt) {
      const bool composite = mesh.triangle_composite[t] >= 0;
      best.dt = dt;
      best.limited_by =
          fmt::format("{} {} of body '{}' (h = {:.3e} m, c = {:.4g} m/s, xi = {:.3g})",
                      composite ? "composite element" : "3-node element",
                      composite ? static_cast<Index>(mesh.triangle_composite[t])
                                : mesh.bodies[body].tri3_begin + (t - mesh.bodies[body].triangle_begin),
                      mesh.bodies[body].name, h, speed, xi);
    }
  }
  return best;
}

}  // namespace

StableStep element_stable_time_step(const Model& model) {
  return stable_time_step(model, false);
}

StableStep composite_stable_time_step(const Model& model) {
  return stable_time_step(model, true);
}

StableStep contact_stable_time_step(const Model& model, const ContactParams& params) {
  params.validate();
  if (!model.prepared()) fail("contact time step: the model is not prepared");
  const Mesh& mesh = model.mesh;
  const int n_t = params.points_per_edge;
  std::vector<double> stiffness(mesh.node_count(), 0.0);
  for (const BoundaryEdge& e : mesh.boundary_edges) {
    const Tri3& tri = mesh.triangles[e.triangle];
    const double twice_area =
        2.0 * signed_area(mesh.reference(tri[0]), mesh.reference(tri[1]), mesh.reference(tri[2]));
    const double length = norm(mesh.reference(e.b) - mesh.reference(e.a));
    const double height = twice_area / length;
    // The stiffest pair the edge's body can be in (contact.pair_penalty).
    const double penalty = params.largest_penalty_of(mesh.bodies[mesh.node_body[e.a]].kind);
    const double k_point = (length / n_t) * penalty * model.thickness / height;
    for (int k = 0; k < n_t; ++k) {
      const double s = target_point_parameter(k, n_t);
      stiffness[e.a] += 2.0 * (1.0 - s) * k_point;
      stiffness[e.b] += 2.0 * s * k_point;
    }
  }
  // Nodes whose motion is prescribed in both directions (velocity constraints, rigid groups such
  // as the loading bars with the plate faces they carry) do not integrate their own springs.
  std::vector<std::uint8_t> driven(mesh.node_count(), 0);
  for (const VelocityConstraint& c : model.constraints) {
    for (Index v : c.nodes)
      driven[v] |= static_cast<std::uint8_t>((c.constrain_x ? 1 : 0) | (c.constrain_y ? 2 : 0));
  }
  for (const RigidGroup& g : model.rigid_groups) {
    for (Index v : g.nodes) driven[v] |= static_cast<std::uint8_t>((g.move_x ? 1 : 0) | (g.move_y ? 2 : 0));
  }
  StableStep best{INFINITY, "no boundary edges"};
  for (Index v = 0; v < mesh.node_count(); ++v) {
    if (stiffness[v] <= 0.0 || driven[v] == 3) continue;
    const double dt = 2.0 * std::sqrt(model.mass[v] / stiffness[v]);
    if (dt < best.dt) {
      best.dt = dt;
      best.limited_by = fmt::format("contact springs at node {} of body '{}' (m = {:.3e} kg, k = {:.3e} N/m)",
                                    v, mesh.bodies[mesh.node_body[v]].name, model.mass[v], stiffness[v]);
    }
  }
  return best;
}

}  // namespace gouge
