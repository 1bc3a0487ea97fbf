#include "gouge/solver/time_step.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "gouge/solver/model.hpp"

namespace gouge {

StableStep element_stable_time_step(const Model& model) {
  const Mesh& mesh = model.mesh;
  StableStep best{INFINITY, "no elements"};
  for (Index t = 0; t < mesh.triangles.size(); ++t) {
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

}  // namespace gouge
