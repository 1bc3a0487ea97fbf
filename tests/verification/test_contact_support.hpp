// Helpers shared by the contact tests (unit and verification): a ring-meshed disk, rigid
// placement of a body mesh, materials, and the centre-of-mass kinematics of a body.
#pragma once

#include <omp.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "gouge/core/error.hpp"
#include "gouge/mesh/mesh.hpp"
#include "gouge/solver/model.hpp"
#include "gouge/solver/state.hpp"

namespace gouge::contact_test {

// Runs the enclosing scope on one OpenMP thread: the verification models are small, and on a
// loaded machine the parallel regions of the element and update loops would cost more than they
// save. Restores the previous setting.
class SerialScope {
 public:
  SerialScope() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialScope() { omp_set_num_threads(saved_); }
  SerialScope(const SerialScope&) = delete;
  SerialScope& operator=(const SerialScope&) = delete;

 private:
  int saved_;
};

// A disk of the given radius centred at the origin, meshed by `rings` concentric rings of nodes
// (ring k has 6k nodes at radius k R / rings; the centre is node 0), the rings joined by
// triangles: 1 + 3 rings (rings + 1) nodes, 6 rings^2 triangles, 6 rings boundary edges on the
// inscribed 6 rings-gon. `phase` turns the outer rings by that fraction of their node spacing.
// Node set "all", edge set "boundary".
inline BodyMesh disk_tri3(double radius, int rings) {
  if (rings < 1) fail("disk_tri3: rings = {}: must be >= 1", rings);
  BodyMesh m;
  m.nodes.push_back({0.0, 0.0});
  std::vector<Index> inner{0};
  for (int k = 1; k <= rings; ++k) {
    std::vector<Index> outer;
    const int count = 6 * k;
    for (int j = 0; j < count; ++j) {
      const double a = 2.0 * std::numbers::pi * j / count;
      outer.push_back(static_cast<Index>(m.nodes.size()));
      m.nodes.push_back({radius * k / rings * std::cos(a), radius * k / rings * std::sin(a)});
    }
    auto angle = [&](Index v) {
      const double a = std::atan2(m.nodes[v].y, m.nodes[v].x);
      return a < -1e-12 ? a + 2.0 * std::numbers::pi : a;
    };
    auto add = [&](Index a, Index b, Index c) {
      if (signed_area(m.nodes[a], m.nodes[b], m.nodes[c]) < 0.0) std::swap(b, c);
      m.tri3.push_back({a, b, c});
    };
    if (k == 1) {
      for (int j = 0; j < count; ++j) add(0, outer[j], outer[(j + 1) % count]);
    } else {
      // Zipper round the two rings, always advancing on the ring whose next node comes first.
      const std::size_t ni = inner.size(), no = outer.size();
      std::size_t i = 0, o = 0;
      while (i < ni || o < no) {
        const double next_i = i < ni ? (i + 1 == ni ? 2.0 * std::numbers::pi : angle(inner[i + 1])) : 1e9;
        const double next_o = o < no ? (o + 1 == no ? 2.0 * std::numbers::pi : angle(outer[o + 1])) : 1e9;
        if (next_o <= next_i) {
          add(inner[i % ni], outer[o % no], outer[(o + 1) % no]);
          ++o;
        } else {
          add(inner[i % ni], outer[o % no], inner[(i + 1) % ni]);
          ++i;
        }
      }
    }
    inner = outer;
  }
  std::vector<Index> all(m.nodes.size());
  for (Index v = 0; v < all.size(); ++v) all[v] = v;
  m.node_sets["all"] = all;
  auto& boundary = m.edge_sets["boundary"];
  for (std::size_t j = 0; j < inner.size(); ++j)
    boundary.push_back({inner[j], inner[(j + 1) % inner.size()]});
  return m;
}

// The body mesh turned by `angle` (rad) about the origin.
inline BodyMesh rotated(BodyMesh m, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Vec2& p : m.nodes) p = {c * p.x - s * p.y, s * p.x + c * p.y};
  return m;
}

inline Material elastic(const std::string& name, double density, double youngs, double poisson,
                        PlaneMode mode = PlaneMode::plane_stress, double viscosity = 0.0) {
  Material m;
  m.name = name;
  m.density = density;
  m.youngs_modulus = youngs;
  m.poisson_ratio = poisson;
  m.plane_mode = mode;
  m.viscosity = viscosity;
  return m;
}

// Mass, centre of mass and mean velocity of a body (from the lumped masses and v^{n-1/2}).
struct BodyMotion {
  double mass = 0.0;
  Vec2 position, velocity;
};
inline BodyMotion body_motion(const Model& model, const State& state, Index body) {
  const Body& b = model.mesh.bodies[body];
  BodyMotion r;
  for (Index v = b.node_begin; v < b.node_end; ++v) {
    const double m = model.mass[v];
    r.mass += m;
    r.position += m * Vec2{state.x[v], state.y[v]};
    r.velocity += m * Vec2{state.vx[v], state.vy[v]};
  }
  r.position *= 1.0 / r.mass;
  r.velocity *= 1.0 / r.mass;
  return r;
}

// Least-squares slope of y against x.
inline double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace gouge::contact_test
